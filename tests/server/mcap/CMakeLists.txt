conav_add_test(conav_recording_test
  SOURCES mcap_test.cc
  LIBS conav::recording)
