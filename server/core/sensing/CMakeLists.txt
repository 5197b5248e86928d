# Obstacles from the robot's own laser: a scan turned into circles in the map frame, and the
# circles tracked over scans for their velocity; the simulated laser and camera. Eigen and
# geometry only.
add_library(conav_sensing camera_simulator.cc map_returns.cc obstacle_tracker.cc scan_circles.cc
  scan_simulator.cc)
add_library(conav::sensing ALIAS conav_sensing)
target_include_directories(conav_sensing PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(conav_sensing PUBLIC conav::geometry conav::guidance PRIVATE conav::warnings)
