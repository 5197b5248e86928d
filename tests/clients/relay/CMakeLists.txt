conav_add_test(conav_link_relay_test
  SOURCES link_relay_test.cc
  LIBS conav::link_relay)
