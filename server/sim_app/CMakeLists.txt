# conav-sim: the offline tool: plan, study, trial.
add_executable(conav-sim
  main.cc
  plan_command.cc
  study_command.cc
)
target_link_libraries(conav-sim PRIVATE conav::planning conav::sim conav::config conav::report CLI11::CLI11
                      conav::warnings)
