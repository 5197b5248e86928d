conav_add_test(conav_recording_test
  SOURCES recorder_test.cc
  LIBS conav::recording conav::mcap conav::test_support)
