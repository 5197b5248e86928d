# conav-relay: TCP forwarding through an impaired link (delay, jitter, bandwidth, cuts).
add_library(conav_link_relay link_relay.cc relay_options.cc)
add_library(conav::link_relay ALIAS conav_link_relay)
target_include_directories(conav_link_relay PUBLIC ${PROJECT_SOURCE_DIR})
# Boost 1.74's Asio under C++20 needs this (its co_await support predates the standard's).
target_compile_definitions(conav_link_relay PUBLIC BOOST_ASIO_DISABLE_CO_AWAIT)
target_link_libraries(conav_link_relay PUBLIC Threads::Threads CLI11::CLI11 PRIVATE conav::warnings)
add_executable(conav-relay main.cc)
target_link_libraries(conav-relay PRIVATE conav_link_relay conav::client_common CLI11::CLI11
                      conav::warnings)
