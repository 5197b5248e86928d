conav_add_test(conav_guidance_test
  SOURCES
    cbf_filter_test.cc
    clf_test.cc
    grid_obstacles_test.cc
    guidance_test.cc
    haptic_split_test.cc
    lookahead_cbf_test.cc
    path_tracker_test.cc
    qp2d_test.cc
    setpoint_force_test.cc
    tree_path_test.cc
  LIBS conav::guidance conav::test_support)
