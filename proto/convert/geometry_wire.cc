#include "proto/convert/geometry_wire.h"

#include <cmath>
#include <sstream>

#include "proto/convert/wire_error.h"
#include "proto/convert/wire_limits.h"
#include "server/core/geometry/distance_field.h"

namespace conav::convert {

v1::Pose2D to_proto(const geometry::Pose2& p) {
  v1::Pose2D out;
  out.set_x_m(p.x);
  out.set_y_m(p.y);
  out.set_theta_rad(p.theta);
  return out;
}

geometry::Pose2 from_proto(const v1::Pose2D& p) { return {p.x_m(), p.y_m(), p.theta_rad()}; }

geometry::Pose2 checked_pose(const v1::Pose2D& p, const char* field) {
  if (!std::isfinite(p.x_m()) || !std::isfinite(p.y_m()) || !std::isfinite(p.theta_rad())) {
    std::ostringstream s;
    s << field << " must be finite, got (" << p.x_m() << ", " << p.y_m() << ", " << p.theta_rad()
      << ")";
    throw WireError(s.str());
  }
  return from_proto(p);
}

v1::Vector2 to_proto(const Eigen::Vector2d& v) {
  v1::Vector2 out;
  out.set_x(v.x());
  out.set_y(v.y());
  return out;
}

Eigen::Vector2d from_proto(const v1::Vector2& v) { return {v.x(), v.y()}; }

namespace {

void fill_grid_header(const geometry::OccupancyGrid& g, v1::OccupancyGrid* out) {
  out->set_width(g.width);
  out->set_height(g.height);
  out->set_resolution_m(g.resolution_m);
  *out->mutable_origin() = to_proto(g.origin);
  out->set_unknown_free(g.unknown_free);
  out->set_cell_count(g.cells.size());
}

std::shared_ptr<const geometry::DistanceField> grid_from_proto(const v1::OccupancyGrid& g,
                                                               std::string_view parts) {
  const std::string_view cells = g.cells().empty() ? parts : std::string_view(g.cells());
  std::uint64_t n = 0;
  try {
    n = geometry::checked_grid_cells(g.width(), g.height());
  } catch (const std::invalid_argument& e) {
    throw WireError(e.what());
  }
  if (cells.size() != n) {
    throw WireError("map.grid: " + std::to_string(cells.size()) + " cells sent, but " +
                    std::to_string(g.width()) + " x " + std::to_string(g.height()) + " needs " +
                    std::to_string(n));
  }
  geometry::OccupancyGrid grid;
  grid.width = g.width();
  grid.height = g.height();
  grid.resolution_m = g.resolution_m();
  grid.origin = from_proto(g.origin());
  grid.unknown_free = g.unknown_free();
  grid.cells.assign(cells.begin(), cells.end());
  try {
    return std::make_shared<const geometry::DistanceField>(std::move(grid));
  } catch (const std::invalid_argument& e) {
    throw WireError(e.what());  // validate_grid's "map: grid ..." names the field.
  }
}

}  // namespace

v1::Map to_proto_with_cells(const geometry::Map& m, const std::string& name) {
  v1::Map out = to_proto(m, name);
  if (m.grid) {
    const auto& cells = m.grid->grid().cells;
    out.mutable_grid()->set_cells(cells.data(), cells.size());
  }
  return out;
}

v1::Map to_proto(const geometry::Map& m, const std::string& name) {
  v1::Map out;
  out.set_name(name);
  out.set_x_min_m(m.bounds.x_min);
  out.set_y_min_m(m.bounds.y_min);
  out.set_x_max_m(m.bounds.x_max);
  out.set_y_max_m(m.bounds.y_max);
  for (const geometry::Circle& c : m.obstacles) {
    v1::Circle* o = out.add_obstacles();
    o->set_x_m(c.center.x());
    o->set_y_m(c.center.y());
    o->set_radius_m(c.radius_m);
  }
  if (m.grid) fill_grid_header(m.grid->grid(), out.mutable_grid());
  return out;
}

geometry::Map from_proto(const v1::Map& m, std::string_view cells) {
  if (static_cast<std::size_t>(m.obstacles_size()) > kMaxMapObstacles) {
    throw WireError("map: at most " + std::to_string(kMaxMapObstacles) + " obstacles, got " +
                    std::to_string(m.obstacles_size()));
  }
  geometry::Map out;
  out.bounds = {m.x_min_m(), m.y_min_m(), m.x_max_m(), m.y_max_m()};
  out.obstacles.reserve(static_cast<std::size_t>(m.obstacles_size()));
  for (const v1::Circle& c : m.obstacles()) {
    out.obstacles.push_back({Eigen::Vector2d(c.x_m(), c.y_m()), c.radius_m()});
  }
  if (m.has_grid()) out.grid = grid_from_proto(m.grid(), cells);
  return out;
}

}  // namespace conav::convert
