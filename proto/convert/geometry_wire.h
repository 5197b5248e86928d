#pragma once

#include <string>
#include <string_view>

#include <Eigen/Core>

#include "conav/v1/conav.pb.h"
#include "server/core/geometry/map.h"
#include "server/core/geometry/pose2.h"

namespace conav::convert {

/// Poses, vectors, circles and maps between conav.v1 and the core. The from_proto forms that
/// take untrusted input check it and throw WireError naming the
/// field and its values.

v1::Pose2D to_proto(const geometry::Pose2& p);
/// Unchecked: for values the caller produced itself.
geometry::Pose2 from_proto(const v1::Pose2D& p);
/// @throws WireError when a value is not finite; `field` names it.
geometry::Pose2 checked_pose(const v1::Pose2D& p, const char* field);

v1::Vector2 to_proto(const Eigen::Vector2d& v);
Eigen::Vector2d from_proto(const v1::Vector2& v);

/// The map as replies carry it: a grid without its cells (`cell_count` set), which
/// GetMapParts streams (append_cells).
v1::Map to_proto(const geometry::Map& m, const std::string& name);
/// The map with its grid's cells inline (UploadMap's form, for grids that fit one message).
v1::Map to_proto_with_cells(const geometry::Map& m, const std::string& name);
/// A map off the wire: a grid's cells are its own (`m.grid.cells`) or, when those are
/// empty, `cells` (gathered from MapParts). The grid's distance field is built here.
/// @throws WireError for more than kMaxMapObstacles obstacles, a grid whose cells are not
///   width * height, a size past kMaxGridCells, cells outside 0-100 and 255, a resolution or
///   origin out of range; the map's geometry (finite, bounds, radii) is checked where it is
///   stored.
geometry::Map from_proto(const v1::Map& m, std::string_view cells = {});

}  // namespace conav::convert
