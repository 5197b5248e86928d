# Every conversion between conav.v1 messages and the core's and session's structs, both ways,
# and all validation of what comes off the wire (its limits: wire_limits.h).
add_library(conav_proto_convert
  geometry_wire.cc
  overrides_wire.cc
  session_wire.cc
  stream_wire.cc
  tree_wire.cc
)
add_library(conav::proto_convert ALIAS conav_proto_convert)
target_include_directories(conav_proto_convert PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(conav_proto_convert PUBLIC conav::proto conav::session PRIVATE conav::warnings)
