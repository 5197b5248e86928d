conav_add_test(conav_app_test
  SOURCES server_config_test.cc server_runtime_test.cc
  LIBS conav_app_support)
target_compile_definitions(conav_app_test PRIVATE CONAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
