# conav-sim-robot: a simulated base as its own process, speaking ROS 2 topics over Cyclone DDS,
# with a simulated laser of a --world file.
add_executable(conav-sim-robot main.cc)
target_link_libraries(conav-sim-robot PRIVATE conav::client_common conav::devices_sim conav::devices_dds conav::config
                      CLI11::CLI11
                      conav::warnings)
