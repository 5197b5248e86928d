# MCAP files (writer, reader) and conav's recordings in them: their topics, and reading one
# back (conav-ctl replay). Free of the session layer: a client reads recordings with it.
add_library(conav_mcap
  mcap_reader.cc
  mcap_writer.cc
  replay.cc
)
add_library(conav::mcap ALIAS conav_mcap)
target_include_directories(conav_mcap PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(conav_mcap
  PUBLIC conav::proto conav::report conav::common nlohmann_json::nlohmann_json
  PRIVATE conav::proto_convert conav::warnings)
