conav_add_test(conav_devices_dds_test
  SOURCES dds_map_listener_test.cc dds_robot_base_test.cc dds_tf_listener_test.cc tf_pose_test.cc
  LIBS conav::devices_dds)
target_compile_definitions(conav_devices_dds_test PRIVATE CONAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
