#pragma once

#include <string>

#include "server/core/geometry/pose2.h"

namespace conav::config {

/// Parses "x,y,theta" (metres, metres, radians) as typed on a command line.
/// @throws std::invalid_argument when it is not three finite numbers separated by commas.
geometry::Pose2 parse_pose_text(const std::string& text);

}  // namespace conav::config
