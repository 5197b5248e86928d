# conav-sim-haptic: a simulated stylus (with its virtual pilot) as its own process, on UDP or
# DDS (sim_stylus); main.cc picks the transport.
add_library(conav_sim_stylus STATIC sim_stylus.cc)
target_include_directories(conav_sim_stylus PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(conav_sim_stylus PUBLIC conav::devices_sim conav::devices_udp
                      conav::devices_dds PRIVATE conav::warnings)
add_executable(conav-sim-haptic main.cc)
target_link_libraries(conav-sim-haptic PRIVATE conav_sim_stylus conav::client_common CLI11::CLI11
                      conav::warnings)
