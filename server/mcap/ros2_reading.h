#pragma once

#include "server/mcap/mcap_reader.h"

namespace conav::mcap {

/// A `ros2`-profile recording's messages read back as conav's own, on a `conav` recording's
/// topics (recording_topics.h), so that replay() and conav-ctl convert take either profile:
/// /odom as robot states, /cmd_vel as drive commands, /conav/pilot as pilot commands,
/// /conav/force as guidance replies (the force only, and at_goal once /odom is within the
/// session's goal_tolerance_m of its goal: the guidance itself measures its control point),
/// /conav/path, /conav/tree, and the map (bounds, circles and /map's grid) and the given and
/// sensed obstacles from /conav/obstacles. What ROS messages do not carry (round trips,
/// compute times, rejections, snapshots) is not there. The metadata (conav.session) is kept.
/// @throws std::runtime_error for a message that does not decode as its channel's type.
McapFile conav_messages_of_ros2(const McapFile& ros2);

}  // namespace conav::mcap
