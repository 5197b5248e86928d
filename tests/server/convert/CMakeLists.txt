conav_add_test(conav_server_convert_test
  SOURCES overrides_wire_test.cc session_wire_test.cc stream_wire_test.cc
  LIBS conav::server_convert)
