# MCAP files (writer, reader) and conav's recordings in them, in either profile (conav's
# protobuf, or ROS 2's CDR as rosbag2 writes it): their topics, and reading one back
# (conav-ctl replay, convert). Free of the session layer: a client reads recordings with it.
add_library(conav_mcap
  camera_image.cc
  conav_profile_writer.cc
  descriptor_set.cc
  mcap_reader.cc
  mcap_writer.cc
  recording_writer.cc
  replay.cc
  ros2_messages.cc
  ros2_profile_writer.cc
  ros2_reading.cc
  ros2_schemas.cc
)
add_library(conav::mcap ALIAS conav_mcap)
target_include_directories(conav_mcap PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(conav_mcap
  PUBLIC conav::proto conav::foxglove_proto conav::report conav::common nlohmann_json::nlohmann_json
  PRIVATE conav::proto_convert conav::warnings)
