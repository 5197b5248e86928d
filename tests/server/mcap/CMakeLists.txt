conav_add_test(conav_mcap_test
  SOURCES mcap_test.cc ros2_profile_test.cc
  LIBS conav::mcap conav::test_support)
