# The gRPC service: each rpc converts in (proto/convert), calls the session layer, converts
# out, and maps errors to status codes. No decisions.
add_library(conav_service
  camera_reactors.cc
  camera_slots.cc
  conav_service.cc
  delayed_calls.cc
  map_parts_reactors.cc
  pilot_reactor.cc
  robot_reactor.cc
  session_stream.cc
  status.cc
  watch_reactor.cc
)
add_library(conav::service ALIAS conav_service)
target_include_directories(conav_service PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(conav_service PUBLIC conav::session conav::proto
                      PRIVATE conav::server_convert conav::warnings)
