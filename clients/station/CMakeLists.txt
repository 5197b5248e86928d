# conav-station: the haptic station's link to a session: stylus -> u_ref, force -> stylus.
add_executable(conav-station main.cc station_device.cc)
target_link_libraries(conav-station PRIVATE conav::client_common conav::devices_sim conav::devices_udp conav::devices_dds CLI11::CLI11
                      Threads::Threads conav::warnings)
