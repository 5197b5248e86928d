# The recorder thread that writes sessions' streams and snapshots to MCAP files
# (server/mcap) with protobuf schemas.
add_library(conav_recording
  recorder.cc
)
add_library(conav::recording ALIAS conav_recording)
target_include_directories(conav_recording PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(conav_recording
  PUBLIC conav::session conav::mcap conav::proto
  PRIVATE conav::server_convert conav::warnings)
