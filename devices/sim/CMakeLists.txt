# Simulated devices: a kinematic unicycle base and a stylus held by a virtual agreeable pilot.
add_library(conav_devices_sim sim_robot_base.cc sim_haptic_device.cc)
add_library(conav::devices_sim ALIAS conav_devices_sim)
target_include_directories(conav_devices_sim PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(conav_devices_sim PUBLIC conav::devices_api conav::stylus PRIVATE conav::warnings)
