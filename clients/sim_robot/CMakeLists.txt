# conav-sim-robot: a simulated base as its own process, speaking ROS 2 topics over Cyclone DDS,
# with a simulated laser of a --world file (sim_ros_base); main.cc wires it.
add_library(conav_sim_ros_base STATIC sim_localization.cc sim_ros_base.cc)
target_include_directories(conav_sim_ros_base PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(conav_sim_ros_base PUBLIC conav::devices_sim conav::devices_dds conav::config
                      CLI11::CLI11 PRIVATE conav::warnings)
add_executable(conav-sim-robot main.cc)
target_link_libraries(conav-sim-robot PRIVATE conav_sim_ros_base conav::client_common conav::warnings)
