# The seed's simulation study (§IV-A): random environments, virtual pilots (eq. (10)), trials
# of Algorithm 1 in closed loop, and the multi-threaded study runner.
add_library(conav_sim
  environment.cc
  study.cc
  study_params.cc
  stylus_pilot.cc
  trial.cc
  trial_recorder.cc
  unicycle.cc
  unicycle_trial.cc
  virtual_pilot.cc
)
add_library(conav::sim ALIAS conav_sim)
target_include_directories(conav_sim PUBLIC ${PROJECT_SOURCE_DIR})
find_package(Threads REQUIRED)
target_link_libraries(conav_sim PUBLIC conav::guidance conav::planning conav::stylus PRIVATE Threads::Threads
                      conav::warnings)
