# conav-server: config -> params, the running parts (ServerRuntime), signals. The units are a
# library of their own, for their tests; main.cc wires them.
add_library(conav_app_support STATIC metrics.cc replica_header.cc server_config.cc server_flags.cc
                                     server_runtime.cc)
target_include_directories(conav_app_support PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(conav_app_support PUBLIC conav::service conav::config conav::store conav::http conav::foxglove
                      conav::recording CLI11::CLI11 spdlog::spdlog
                      PRIVATE yaml-cpp prometheus-cpp::pull ${CIVETWEB_CPP} gRPC::grpc++_reflection conav::warnings)
add_executable(conav-server main.cc)
target_link_libraries(conav-server PRIVATE conav_app_support conav::warnings)
