# Park & Kuipers metric and steering law, the backward RRT* (OMPL base API), the finished tree
# and its edge-point index (nanoflann). No network, no device, no clock but the time budget.
add_library(conav_planning
  backward_rrt_star.cc
  collision_checker.cc
  edge_index.cc
  egopolar.cc
  entry_node.cc
  ompl_problem.cc
  plan_tree.cc
  planned_tree.cc
  planner_params.cc
  position_grid.cc
  steering_law.cc
  tree.cc
)
add_library(conav::planning ALIAS conav_planning)
target_include_directories(conav_planning PUBLIC ${PROJECT_SOURCE_DIR})
# OMPL stays PRIVATE: only backward_rrt_star.h and ompl_problem.h expose it, and whoever
# includes those links conav::ompl itself. The rest (trees, paths, the metric) is OMPL-free,
# so the guidance library cannot include OMPL even by accident.
target_link_libraries(conav_planning
  PUBLIC conav::geometry
  PRIVATE conav::ompl nanoflann::nanoflann conav::warnings)
