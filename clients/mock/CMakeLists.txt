# conav-mock: virtual pilots and simulated robots on the real API, for tests and the demo.
add_executable(conav-mock main.cc mock_session.cc)
target_link_libraries(conav-mock PRIVATE conav::client_common conav::report CLI11::CLI11
                      nlohmann_json::nlohmann_json Threads::Threads conav::warnings)
