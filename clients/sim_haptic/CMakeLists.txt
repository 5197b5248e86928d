# conav-sim-haptic: a simulated stylus (with its virtual pilot) as its own process, on UDP or DDS.
add_executable(conav-sim-haptic main.cc)
target_link_libraries(conav-sim-haptic PRIVATE conav::client_common conav::devices_sim conav::devices_udp conav::devices_dds CLI11::CLI11
                      conav::warnings)
