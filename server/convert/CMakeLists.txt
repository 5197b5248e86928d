# The server's half of the wire: session requests (with their overrides) in, what observers
# see out, and the streams' commands and states against the session layer. Used by the
# service, the recorder and the fuzzers; no client links it.
add_library(conav_server_convert
  overrides_wire.cc
  session_wire.cc
  stream_wire.cc
)
add_library(conav::server_convert ALIAS conav_server_convert)
target_include_directories(conav_server_convert PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(conav_server_convert PUBLIC conav::proto_convert conav::session
                      PRIVATE conav::warnings)
