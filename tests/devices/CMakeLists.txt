conav_add_test(conav_devices_test
  SOURCES udp_datagram_test.cc udp_link_test.cc
  LIBS conav::devices_udp)
