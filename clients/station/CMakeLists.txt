# conav-station: the haptic station's link to a session: stylus -> u_ref, force -> stylus.
# The units (rendering, the pilot stream, the device, the flags) are a library of their own,
# for their tests; main.cc wires them.
add_library(conav_station_render STATIC force_renderer.cc pilot_stream.cc station_device.cc
                                        station_options.cc station_screen.cc station_stats.cc)
target_include_directories(conav_station_render PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(conav_station_render PUBLIC conav::client_common conav::devices_api
                      conav::devices_sim conav::devices_udp conav::devices_dds conav::screen
                      CLI11::CLI11 Threads::Threads PRIVATE nlohmann_json::nlohmann_json
                      conav::warnings)
add_executable(conav-station main.cc)
target_link_libraries(conav-station PRIVATE conav_station_render conav::warnings)
