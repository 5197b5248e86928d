conav_add_test(conav_devices_sim_test
  SOURCES jpeg_codec_test.cc sim_devices_test.cc
  LIBS conav::devices_sim)
