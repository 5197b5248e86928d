conav_add_test(conav_service_test
  SOURCES auth_throttle_test.cc conav_service_test.cc
  LIBS conav::service)
