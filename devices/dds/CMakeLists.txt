# Cyclone DDS adapters, wire-compatible with ROS 2 (rmw_cyclonedds): a robot base on /odom and
# /cmd_vel, its pose from TF localization (/tf, /tf_static), its map (/map), a laser on /scan, a haptic device on /phantom/pose and /phantom/force_feedback. The generated C types
# get a target of their own, without our warnings.
idlc_generate(TARGET conav_ros2_idl FILES idl/ros2_messages.idl DEFAULT_EXTENSIBILITY final)
add_library(conav_devices_dds dds_camera.cc dds_haptic_device.cc dds_laser_scanner.cc dds_map_listener.cc dds_robot_base.cc
                              dds_tf_listener.cc ros2_conversions.cc ros2_entities.cc
                              tf_localized_base.cc tf_pose.cc)
add_library(conav::devices_dds ALIAS conav_devices_dds)
target_include_directories(conav_devices_dds PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(conav_devices_dds PUBLIC conav::devices_api conav::sensing conav_ros2_idl CycloneDDS::ddsc
                      Threads::Threads PRIVATE conav::warnings)
