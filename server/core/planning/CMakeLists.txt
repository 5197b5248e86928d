# Park & Kuipers metric and steering law, the backward RRT* (OMPL base API), the finished tree
# and its edge-point index (nanoflann). No network, no device, no clock but the time budget.
add_library(conav_planning
  backward_rrt_star.cc
  collision_checker.cc
  edge_index.cc
  egopolar.cc
  ompl_problem.cc
  plan_tree.cc
  planned_tree.cc
  planner_params.cc
  steering_law.cc
  tree.cc
)
add_library(conav::planning ALIAS conav_planning)
target_include_directories(conav_planning PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(conav_planning
  PUBLIC conav::geometry conav::ompl
  PRIVATE nanoflann::nanoflann conav::warnings)
