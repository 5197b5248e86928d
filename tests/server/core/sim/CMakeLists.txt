conav_add_test(conav_sim_test
  SOURCES dynamic_obstacle_test.cc environment_test.cc study_test.cc trial_test.cc unicycle_test.cc
  LIBS conav::sim)
