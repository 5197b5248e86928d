# What both sides of the wire speak, between conav.v1 messages and the core's structs:
# geometry, maps, the tree, obstacles, the guidance reply's set-point, and the wire's limits
# (wire_limits.h) and error (WireError). Free of the server: clients link it. The server's
# half (session requests, overrides, stream state) is server/convert.
add_library(conav_proto_convert
  geometry_wire.cc
  obstacles_wire.cc
  reply_wire.cc
  scan_wire.cc
  tree_wire.cc
)
add_library(conav::proto_convert ALIAS conav_proto_convert)
target_include_directories(conav_proto_convert PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(conav_proto_convert PUBLIC conav::proto conav::guidance conav::planning
                      conav::sensing
                      PRIVATE conav::warnings)
