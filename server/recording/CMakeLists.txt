# Recordings: MCAP files (writer, reader) and the recorder thread that writes sessions' streams
# and snapshots to them with protobuf schemas.
add_library(conav_recording
  mcap_reader.cc
  mcap_writer.cc
  recorder.cc
  replay.cc
)
add_library(conav::recording ALIAS conav_recording)
target_include_directories(conav_recording PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(conav_recording
  PUBLIC conav::session conav::proto conav::report conav::common nlohmann_json::nlohmann_json
  PRIVATE conav::proto_convert conav::warnings)
