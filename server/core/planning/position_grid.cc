#include "server/core/planning/position_grid.h"

#include <algorithm>
#include <cmath>

#include "server/core/common/check.h"

namespace conav::planning {

PositionGrid::PositionGrid(const geometry::Bounds& bounds, double cell_m)
    : bounds_(bounds), cell_m_(cell_m) {
  CONAV_THROW_UNLESS(std::isfinite(cell_m) && cell_m > 0.0, "grid: cell_m must be > 0");
  columns_ = std::max(1, static_cast<int>(std::ceil(bounds.width_m() / cell_m)));
  rows_ = std::max(1, static_cast<int>(std::ceil(bounds.height_m() / cell_m)));
  cells_.resize(static_cast<std::size_t>(columns_) * static_cast<std::size_t>(rows_));
}

void PositionGrid::clear() {
  for (std::vector<NodeId>& c : cells_) c.clear();
  positions_.clear();
  size_ = 0;
}

namespace {

/// floor(offset / cell) clamped to [0, count - 1] before the cast (a far or non-finite
/// coordinate must not overflow the int).
int cell_index(double offset, double cell_m, int count) {
  const double i = std::floor(offset / cell_m);
  if (!(i > 0.0)) return 0;
  return i >= count - 1 ? count - 1 : static_cast<int>(i);
}

}  // namespace

int PositionGrid::column(double x) const {
  return cell_index(x - bounds_.x_min, cell_m_, columns_);
}

int PositionGrid::row(double y) const { return cell_index(y - bounds_.y_min, cell_m_, rows_); }

void PositionGrid::add(NodeId id, double x, double y) {
  if (positions_.size() <= id) positions_.resize(id + 1);
  positions_[id] = {x, y};
  cells_[static_cast<std::size_t>(row(y)) * columns_ + column(x)].push_back(id);
  ++size_;
}

void PositionGrid::scan(int i, int j, double x, double y, std::vector<Neighbour>& out) const {
  for (NodeId id : cells_[static_cast<std::size_t>(j) * columns_ + i]) {
    const double dx = x - positions_[id].first, dy = y - positions_[id].second;
    out.emplace_back(std::sqrt(dx * dx + dy * dy), id);
  }
}

void PositionGrid::nearest_k(double x, double y, std::size_t k, std::vector<Neighbour>& out) const {
  out.clear();
  if (k == 0 || size_ == 0) return;
  const int ci = column(x), cj = row(y);
  const int max_ring = std::max(columns_, rows_);
  const auto by_distance = [](const Neighbour& a, const Neighbour& b) { return a < b; };
  for (int ring = 0; ring <= max_ring; ++ring) {
    // Every node of this ring and beyond is at least (ring - 1) cells away (the query may sit
    // anywhere in its own cell, or outside the bounds in a border cell): once k are known
    // nearer than that, no farther ring can change the answer.
    if (out.size() >= k && ring >= 1) {
      std::nth_element(out.begin(), out.begin() + static_cast<std::ptrdiff_t>(k - 1), out.end(),
                       by_distance);
      out.resize(k);
      const double kth = std::max_element(out.begin(), out.end(), by_distance)->first;
      const double outside =
          x < bounds_.x_min || x > bounds_.x_max || y < bounds_.y_min || y > bounds_.y_max
              ? 0.0
              : (ring - 1) * cell_m_;
      if (outside > kth) break;
    }
    for (int j = cj - ring; j <= cj + ring; ++j) {
      if (j < 0 || j >= rows_) continue;
      const bool edge_row = j == cj - ring || j == cj + ring;
      for (int i = ci - ring; i <= ci + ring; i += edge_row ? 1 : 2 * ring) {
        if (i >= 0 && i < columns_) scan(i, j, x, y, out);
        if (ring == 0) break;
      }
    }
  }
  std::sort(out.begin(), out.end(), by_distance);
  if (out.size() > k) out.resize(k);
}

void PositionGrid::nearest_r(double x, double y, double radius, std::vector<Neighbour>& out) const {
  out.clear();
  if (size_ == 0 || !(radius >= 0.0)) return;
  const int i0 = column(x - radius), i1 = column(x + radius);
  const int j0 = row(y - radius), j1 = row(y + radius);
  for (int j = j0; j <= j1; ++j) {
    for (int i = i0; i <= i1; ++i) {
      const std::size_t before = out.size();
      scan(i, j, x, y, out);
      // Keep only those within the radius.
      out.erase(std::remove_if(out.begin() + static_cast<std::ptrdiff_t>(before), out.end(),
                               [radius](const Neighbour& n) { return !(n.first <= radius); }),
                out.end());
    }
  }
}

}  // namespace conav::planning
