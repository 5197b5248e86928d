# Simulated devices: a kinematic unicycle base, a stylus held by a virtual agreeable pilot, and
# JPEG (libjpeg-turbo) for the simulated camera's frames.
find_package(PkgConfig REQUIRED)
pkg_check_modules(TURBOJPEG REQUIRED IMPORTED_TARGET libturbojpeg)
add_library(conav_devices_sim jpeg_codec.cc sim_robot_base.cc sim_haptic_device.cc)
add_library(conav::devices_sim ALIAS conav_devices_sim)
target_include_directories(conav_devices_sim PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(conav_devices_sim PUBLIC conav::devices_api conav::stylus conav::sensing
                      PRIVATE PkgConfig::TURBOJPEG conav::warnings)
