# The guidance of the seed (Algorithms 1-3, eq. (5)-(11)): temp goal, new path, CLF, CBF-QP,
# force and its haptic split. Eigen and the finished tree only: no OMPL, no network.
add_library(conav_guidance
  backup_check.cc
  cbf_filter.cc
  clf.cc
  grid_obstacles.cc
  guidance.cc
  guidance_params.cc
  haptic_split.cc
  lookahead.cc
  path_reroute.cc
  path_tracker.cc
  qp2d.cc
  setpoint_force.cc
  shield.cc
  tree_path.cc
  tuned_defaults.cc
)
add_library(conav::guidance ALIAS conav_guidance)
target_include_directories(conav_guidance PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(conav_guidance PUBLIC conav::planning PRIVATE conav::warnings)
