conav_add_test(conav_planning_test
  SOURCES
    backward_rrt_star_test.cc
    collision_checker_test.cc
    edge_index_test.cc
    egopolar_test.cc
    entry_node_test.cc
    plan_tree_test.cc
    position_grid_test.cc
    planned_tree_test.cc
    planner_params_test.cc
    steering_law_test.cc
    tree_test.cc
  LIBS conav::planning conav::test_support conav::ompl)
