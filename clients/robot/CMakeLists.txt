# conav-robot: relays the base's odometry into a session and drives the base, with a deadman;
# sends the laser's obstacles to the session.
add_executable(conav-robot main.cc laser_link.cc)
target_link_libraries(conav-robot PRIVATE conav::client_common conav::devices_sim conav::devices_dds conav::config
                      CLI11::CLI11 Threads::Threads conav::warnings)
