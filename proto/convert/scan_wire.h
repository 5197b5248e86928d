#pragma once

#include "conav/v1/conav.pb.h"
#include "server/core/geometry/pose2.h"
#include "server/core/sensing/scan_circles.h"

namespace conav::convert {

/// A laser scan, as UpdateObstacles carries it beside the sensed set: what the robot's laser
/// saw from `laser_in_map` when it had the scan (`stamp_s`, Unix seconds).
v1::LaserScan to_proto(const sensing::LaserScan& scan, const geometry::Pose2& laser_in_map,
                       double stamp_s);
/// @throws WireError naming the first field out of the ranges conav.proto gives beside them
///   (kMaxScanRanges beams; the ranges themselves are never refused: a bad one is no return).
void check(const v1::LaserScan& scan);

}  // namespace conav::convert
