conav_add_test(conav_service_test
  SOURCES conav_service_test.cc map_parts_test.cc
  LIBS conav::service conav::server_convert conav::client_common)
conav_add_test(conav_command_cost_test
  SOURCES command_cost_test.cc
  LIBS conav::service conav::recording conav::test_support)
