#include "server/core/geometry/distance_field.h"

#include <algorithm>
#include <cmath>

namespace conav::geometry {
namespace {

constexpr double kFar = 1e20;  // "No blocking cell on this line": finite, so no inf - inf.

/// The 1-D squared distance transform of f over n samples (Felzenszwalb-Huttenlocher): for
/// each q, d[q] = min_p (q - p)^2 + f[p], and arg[q] that p. v and z are scratch of n and
/// n + 1.
void transform_1d(const double* f, std::size_t n, double* d, std::uint32_t* arg, int* v,
                  double* z) {
  int k = 0;
  v[0] = 0;
  z[0] = -kFar;
  z[1] = kFar;
  const auto meet = [&](int q, int r) {  // Where the parabolas from q and r cross.
    return ((f[q] + double(q) * q) - (f[r] + double(r) * r)) / (2.0 * q - 2.0 * r);
  };
  for (int q = 1; q < static_cast<int>(n); ++q) {
    double s = meet(q, v[k]);
    while (s <= z[k]) {  // Never past k = 0: s > -kFar for every finite f.
      --k;
      s = meet(q, v[k]);
    }
    ++k;
    v[k] = q;
    z[k] = s;
    z[k + 1] = kFar;
  }
  k = 0;
  for (int q = 0; q < static_cast<int>(n); ++q) {
    while (z[k + 1] < q) ++k;
    const int r = v[k];
    d[q] = double(q - r) * (q - r) + f[r];
    arg[q] = static_cast<std::uint32_t>(r);
  }
}

}  // namespace

DistanceField::DistanceField(OccupancyGrid grid)
    : grid_(std::move(grid)),
      cos_(std::cos(grid_.origin.theta)),
      sin_(std::sin(grid_.origin.theta)) {
  validate_grid(grid_);
  const std::uint32_t w = grid_.width, h = grid_.height;
  const std::size_t n = static_cast<std::size_t>(w) * h;
  const std::size_t line = std::max(w, h);
  std::vector<double> f(line), d(line), z(line + 1);
  std::vector<int> v(line);
  std::vector<std::uint32_t> arg(line);
  // Along the rows: squared distance (cells^2) to the nearest blocking cell of the same row,
  // and its column. Floats hold these integers exactly up to 4096^2.
  std::vector<float> row_d(n);
  std::vector<std::uint16_t> row_x(n);
  for (std::uint32_t y = 0; y < h; ++y) {
    for (std::uint32_t x = 0; x < w; ++x)
      f[x] = grid_.blocks(grid_.cells[grid_.index(x, y)]) ? 0.0 : kFar;
    transform_1d(f.data(), w, d.data(), arg.data(), v.data(), z.data());
    for (std::uint32_t x = 0; x < w; ++x) {
      row_d[grid_.index(x, y)] = static_cast<float>(std::min(d[x], kFar));
      row_x[grid_.index(x, y)] = static_cast<std::uint16_t>(arg[x]);
    }
  }
  // Along the columns over those: the nearest blocking cell of the whole grid.
  nearest_.assign(n, kNone);
  for (std::uint32_t x = 0; x < w; ++x) {
    for (std::uint32_t y = 0; y < h; ++y) f[y] = row_d[grid_.index(x, y)];
    transform_1d(f.data(), h, d.data(), arg.data(), v.data(), z.data());
    for (std::uint32_t y = 0; y < h; ++y) {
      if (d[y] >= kFar * 0.5) continue;  // No blocking cell anywhere.
      const std::uint32_t ny = arg[y];
      nearest_[grid_.index(x, y)] =
          static_cast<std::uint32_t>(grid_.index(row_x[grid_.index(x, ny)], ny));
    }
  }
}

Eigen::Vector2d DistanceField::to_cells(const Eigen::Vector2d& p) const {
  const Eigen::Vector2d d = (p - grid_.origin.position()) / grid_.resolution_m;
  return {cos_ * d.x() + sin_ * d.y(), -sin_ * d.x() + cos_ * d.y()};
}

double DistanceField::clearance_m(const Eigen::Vector2d& p) const {
  // In the grid's frame, in cells: one rotation a query (the planner asks per edge point).
  const Eigen::Vector2d q = to_cells(p);
  const double w = grid_.width, h = grid_.height, res = grid_.resolution_m;
  const bool inside = q.x() >= 0.0 && q.y() >= 0.0 && q.x() < w && q.y() < h;
  const auto x = static_cast<std::uint32_t>(std::clamp(std::floor(q.x()), 0.0, w - 1.0));
  const auto y = static_cast<std::uint32_t>(std::clamp(std::floor(q.y()), 0.0, h - 1.0));
  double best = std::numeric_limits<double>::infinity();
  if (const std::uint32_t f = nearest(x, y); f != kNone) {
    const Eigen::Vector2d c(x + 0.5, y + 0.5);
    const Eigen::Vector2d o((f % grid_.width) + 0.5, (f / grid_.width) + 0.5);
    // Triangle inequality twice: |p - wall| >= |c - o| - |p - c| - half the cell diagonal.
    best = ((c - o).norm() - (q - c).norm()) * res - cell_radius_m();
  }
  if (!grid_.unknown_free) {  // Beyond the edge is unknown: the edge is a wall.
    const double edge = std::min({q.x(), q.y(), w - q.x(), h - q.y()}) * res;
    best = std::min(best, inside ? edge : std::min(edge, 0.0));
  }
  return best;
}

std::size_t DistanceField::nearby_cells(const Eigen::Vector2d& p, double range_m,
                                        std::span<Eigen::Vector2d> out) const {
  constexpr std::size_t kMaxSectors = 64;
  const std::size_t sectors = std::min(out.size(), kMaxSectors);
  if (sectors == 0) return 0;
  // All in the grid's frame, in cells: one rotation in, one per result out.
  const double res = grid_.resolution_m;
  const Eigen::Vector2d g = to_cells(p);
  const double range = range_m / res, range2 = range * range;
  const double w = grid_.width, h = grid_.height;
  // Per sector (of the map frame's angle): the nearest cell found so far, squared distance.
  double best[kMaxSectors];
  std::uint32_t best_cell[kMaxSectors];
  std::fill(best, best + sectors, std::numeric_limits<double>::infinity());
  const double sector_rad = 2.0 * M_PI / static_cast<double>(sectors);
  // Two rays a sector, sphere-traced: at each point the nearest blocking cell is a candidate
  // (for the sector it lies in), and no blocking cell is nearer than it, so the ray may jump
  // that far. Directions by turning the first a step at a time (no trigonometry a ray).
  const std::size_t rays = 2 * sectors;
  const double step_rad = M_PI / static_cast<double>(sectors);
  const double cs = std::cos(step_rad), sn = std::sin(step_rad);
  Eigen::Vector2d dir(std::cos(0.5 * step_rad), std::sin(0.5 * step_rad));
  for (std::size_t i = 0; i < rays;
       ++i, dir = {cs * dir.x() - sn * dir.y(), sn * dir.x() + cs * dir.y()}) {
    std::uint32_t last = kNone;
    for (double t = 0.0; t <= range;) {
      const Eigen::Vector2d q = g + t * dir;
      if (!(q.x() >= 0.0 && q.y() >= 0.0 && q.x() < w && q.y() < h)) break;
      const std::uint32_t f = nearest_[grid_.index(static_cast<std::uint32_t>(q.x()),
                                                   static_cast<std::uint32_t>(q.y()))];
      if (f == kNone) break;  // Nothing blocks anywhere.
      const Eigen::Vector2d o((f % grid_.width) + 0.5, (f / grid_.width) + 0.5);
      if (f != last) {
        last = f;
        const Eigen::Vector2d rel = o - g;
        const double d2 = rel.squaredNorm();
        if (d2 <= range2) {
          double ang = std::atan2(rel.y(), rel.x()) + grid_.origin.theta;  // The map's angle.
          ang -= 2.0 * M_PI * std::floor(ang / (2.0 * M_PI));
          const auto sec = std::min(sectors - 1, static_cast<std::size_t>(ang / sector_rad));
          if (d2 < best[sec]) {
            best[sec] = d2;
            best_cell[sec] = f;
          }
        }
      }
      const double gap = (q - o).norm();
      if (gap < 1.0) break;  // At the wall.
      t += gap;
    }
  }
  std::size_t n = 0;
  for (std::size_t sec = 0; sec < sectors; ++sec) {
    if (!std::isfinite(best[sec])) continue;
    out[n++] = grid_.centre(best_cell[sec] % grid_.width, best_cell[sec] / grid_.width);
  }
  return n;
}

std::size_t DistanceField::bytes() const {
  return nearest_.size() * sizeof(std::uint32_t) + grid_.cells.size() + sizeof(*this);
}

}  // namespace conav::geometry
