# conav-load: paced pilot streams and their round trips, in rounds alternating with a bare
# echo process (conav-load serve-echo).
add_executable(conav-load echo_process.cc echo_server.cc load_rounds.cc main.cc paced_stream.cc)
target_link_libraries(conav-load PRIVATE conav::client_common CLI11::CLI11
                      nlohmann_json::nlohmann_json Threads::Threads conav::warnings)
