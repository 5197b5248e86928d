#pragma once

#include <string>
#include <string_view>

namespace conav::mcap {

/// The complete message definition of a ROS 2 message type (e.g. "nav_msgs/msg/Odometry") in
/// rosbag2's `ros2msg` encoding: its .msg text, then every type it depends on once, each
/// after a line of 80 '=' and a line "MSG: pkg/Name" (rosbag2's
/// docs/message_definition_encoding.md; the names and their order as rosbag2's
/// LocalMessageDefinitionSource writes them: as the fields name them, sorted). The texts are
/// Jazzy's (ros2/common_interfaces and rcl_interfaces), comments left out.
/// @throws std::invalid_argument for a type conav does not write.
std::string ros2msg_definition(std::string_view type);

}  // namespace conav::mcap
