#pragma once

#include <cstddef>

#include "server/core/geometry/distance_field.h"
#include "server/core/geometry/pose2.h"
#include "server/core/sensing/scan_circles.h"

namespace conav::sensing {

/// How near a return must come to the map's blocking cells to be the map's own (m): half a
/// cell's diagonal at 0.05 m (0.035; DistanceField::clearance_m's bound), the laser's noise
/// (3 sigma of 0.01) and a localization that is a few centimetres off.
inline constexpr double kMapReturnM = 0.12;

/// Turns the returns of `scan` (from a laser at `laser_in_map`) that fall on the map's walls,
/// within `tolerance_m` of a blocking cell of `field`, into no return (+infinity), so that
/// scan_circles sees only what the map does not hold: a building's walls and furniture never
/// become sensed obstacles, while a person standing by a wall (whose front is further from it)
/// still does. Returns how many it masked.
std::size_t mask_map_returns(LaserScan& scan, const geometry::Pose2& laser_in_map,
                             const geometry::DistanceField& field,
                             double tolerance_m = kMapReturnM);

}  // namespace conav::sensing
