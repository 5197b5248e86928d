# conav-load: paced pilot streams and their round trips, against a bare echo in the same run.
add_executable(conav-load main.cc echo_server.cc paced_stream.cc)
target_link_libraries(conav-load PRIVATE conav::client_common CLI11::CLI11
                      nlohmann_json::nlohmann_json Threads::Threads conav::warnings)
