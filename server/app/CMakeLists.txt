# conav-server: config -> params, wiring, signals.
add_library(conav_app_support STATIC metrics.cc replica_header.cc server_config.cc)
target_include_directories(conav_app_support PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(conav_app_support PUBLIC conav::service conav::config
                      PRIVATE yaml-cpp prometheus-cpp::pull conav::warnings)
add_executable(conav-server main.cc)
target_link_libraries(conav-server PRIVATE conav_app_support conav::store conav::http conav::recording
                      gRPC::grpc++_reflection
                      spdlog::spdlog CLI11::CLI11 conav::warnings)
