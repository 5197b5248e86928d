conav_add_test(conav_proto_convert_test
  SOURCES geometry_wire_test.cc overrides_wire_test.cc session_wire_test.cc stream_wire_test.cc
          tree_wire_test.cc
  LIBS conav::proto_convert)
