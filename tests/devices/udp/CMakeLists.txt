conav_add_test(conav_devices_udp_test
  SOURCES udp_datagram_test.cc udp_link_test.cc
  LIBS conav::devices_udp)
