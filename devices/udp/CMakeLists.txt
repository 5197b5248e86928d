# A Boost.Asio UDP link for haptic devices without ROS: the datagram codec and the links.
add_library(conav_devices_udp udp_datagram.cc udp_haptic_link.cc)
add_library(conav::devices_udp ALIAS conav_devices_udp)
target_include_directories(conav_devices_udp PUBLIC ${PROJECT_SOURCE_DIR})
# Boost 1.74's Asio under C++20 needs this (its co_await support predates the standard's).
target_compile_definitions(conav_devices_udp PUBLIC BOOST_ASIO_DISABLE_CO_AWAIT)
target_link_libraries(conav_devices_udp PUBLIC conav::devices_api conav::common Eigen3::Eigen Threads::Threads
                      PRIVATE conav::warnings)
