# The two seams between conav and hardware: a robot base and a haptic device.
add_library(conav_devices_api INTERFACE)
add_library(conav::devices_api ALIAS conav_devices_api)
target_include_directories(conav_devices_api INTERFACE ${PROJECT_SOURCE_DIR})
target_link_libraries(conav_devices_api INTERFACE conav::geometry)
