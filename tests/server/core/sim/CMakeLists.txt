conav_add_test(conav_sim_test
  SOURCES building_test.cc dynamic_obstacle_test.cc environment_test.cc study_test.cc trial_test.cc unicycle_test.cc
  LIBS conav::sim conav::config)
target_compile_definitions(conav_sim_test PRIVATE CONAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
