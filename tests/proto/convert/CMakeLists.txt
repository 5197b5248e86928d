conav_add_test(conav_proto_convert_test
  SOURCES geometry_wire_test.cc reply_wire_test.cc scan_wire_test.cc tree_wire_test.cc
  LIBS conav::proto_convert)
