conav_add_test(conav_config_test
  SOURCES grid_map_test.cc map_yaml_test.cc pose_text_test.cc study_config_test.cc
  LIBS conav::config PNG::PNG)
target_compile_definitions(conav_config_test PRIVATE CONAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
