# conav-mock: virtual pilots and simulated robots on the real API, for tests and the demo.
add_library(conav_mock_session STATIC mock_report.cc mock_session.cc)
target_include_directories(conav_mock_session PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(conav_mock_session PUBLIC conav::client_common conav::sim conav::report nlohmann_json::nlohmann_json
                      PRIVATE conav::warnings)
add_executable(conav-mock main.cc)
target_link_libraries(conav-mock PRIVATE conav_mock_session conav::report CLI11::CLI11
                      nlohmann_json::nlohmann_json Threads::Threads conav::warnings)
