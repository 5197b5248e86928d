conav_add_test(conav_config_test
  SOURCES map_yaml_test.cc pose_text_test.cc
  LIBS conav::config)
