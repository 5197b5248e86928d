# conav-robot: relays the base's odometry into a session and drives the base, with a deadman
# and a stale-odometry hold (BaseHold); sends the laser's obstacles to the session and the
# robot's /map to the server. The units
# are a library of their own, for their tests; main.cc wires them.
add_library(conav_robot_parts STATIC base_hold.cc camera_link.cc laser_link.cc map_link.cc odometry_stream.cc
                                     robot_devices.cc robot_options.cc)
target_include_directories(conav_robot_parts PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(conav_robot_parts PUBLIC conav::client_common conav::devices_sim
                      conav::devices_dds conav::config CLI11::CLI11 Threads::Threads
                      PRIVATE conav::warnings)
add_executable(conav-robot main.cc)
target_link_libraries(conav-robot PRIVATE conav_robot_parts conav::warnings)
