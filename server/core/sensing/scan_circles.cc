#include "server/core/sensing/scan_circles.h"

#include <cmath>
#include <numbers>

#include <Eigen/Dense>

#include "server/core/common/check.h"

namespace conav::sensing {

void validate(const ScanCircleParams& p) {
  CONAV_THROW_UNLESS(std::isfinite(p.cluster_gap_m) && p.cluster_gap_m > 0.0,
                     "scan: cluster_gap_m must be > 0, got " << p.cluster_gap_m);
  CONAV_THROW_UNLESS(p.min_points >= 3, "scan: min_points must be >= 3, got " << p.min_points);
  CONAV_THROW_UNLESS(std::isfinite(p.min_radius_m) && p.min_radius_m > 0.0 &&
                         std::isfinite(p.max_radius_m) && p.max_radius_m >= p.min_radius_m,
                     "scan: need 0 < min_radius_m <= max_radius_m");
}

namespace {

/// Kasa's fit: minimises sum (x^2 + y^2 + D x + E y + F)^2, a linear least-squares problem.
/// False when the points are (nearly) on a line.
bool fit_circle(const std::vector<Eigen::Vector2d>& pts, Eigen::Vector2d& centre, double& radius) {
  // Centred on the points' mean, for conditioning.
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const Eigen::Vector2d& p : pts) mean += p;
  mean /= static_cast<double>(pts.size());
  Eigen::Matrix3d a = Eigen::Matrix3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  for (const Eigen::Vector2d& p : pts) {
    const Eigen::Vector2d q = p - mean;
    const Eigen::Vector3d row(q.x(), q.y(), 1.0);
    a += row * row.transpose();
    b -= row * q.squaredNorm();
  }
  const Eigen::FullPivLU<Eigen::Matrix3d> lu(a);
  if (lu.rank() < 3) return false;
  const Eigen::Vector3d s = lu.solve(b);
  const Eigen::Vector2d c(-s.x() / 2.0, -s.y() / 2.0);
  const double r2 = c.squaredNorm() - s.z();
  if (!(r2 > 0.0) || !s.allFinite()) return false;
  centre = mean + c;
  radius = std::sqrt(r2);
  return true;
}

/// A bulge of at least this (m), three sigmas of a LIMO lidar's range noise, and this part of
/// the half chord (an arc of 60 degrees has 0.27): below either it is a straight surface.
constexpr double kMinSagittaM = 0.03;
constexpr double kMinBulge = 0.15;

}  // namespace

std::vector<geometry::Circle> scan_circles(const LaserScan& scan, const geometry::Pose2& laser,
                                           const ScanCircleParams& params) {
  std::vector<geometry::Circle> out;
  if (!laser.is_finite() || !std::isfinite(scan.angle_min_rad) ||
      !std::isfinite(scan.angle_increment_rad)) {
    return out;
  }
  const Eigen::Vector2d origin = laser.position();
  std::vector<std::vector<Eigen::Vector2d>> clusters;
  std::vector<Eigen::Vector2d> current;
  double last_range = 0.0;
  const auto close_cluster = [&] {
    if (current.size() >= params.min_points) clusters.push_back(current);
    current.clear();
  };
  for (std::size_t i = 0; i < scan.ranges_m.size(); ++i) {
    const double r = scan.ranges_m[i];
    if (!std::isfinite(r) || r <= scan.range_min_m || r >= scan.range_max_m) {
      close_cluster();
      continue;
    }
    const double a =
        laser.theta + scan.angle_min_rad + static_cast<double>(i) * scan.angle_increment_rad;
    const Eigen::Vector2d p = origin + r * Eigen::Vector2d(std::cos(a), std::sin(a));
    if (!current.empty()) {
      // The beams' own spread at this range, so that far objects are not cut into pieces.
      const double spread = 1.5 * std::max(r, last_range) * std::abs(scan.angle_increment_rad);
      if ((p - current.back()).norm() > params.cluster_gap_m + spread) close_cluster();
    }
    current.push_back(p);
    last_range = r;
  }
  // A full turn: the last cluster may continue into the first.
  const double span =
      std::abs(scan.angle_increment_rad) * static_cast<double>(scan.ranges_m.size());
  if (span >= 2.0 * std::numbers::pi - 1e-6 && !clusters.empty() && !current.empty() &&
      std::isfinite(scan.ranges_m.front()) && scan.ranges_m.front() > scan.range_min_m &&
      scan.ranges_m.front() < scan.range_max_m &&
      (clusters.front().front() - current.back()).norm() <= params.cluster_gap_m + 0.05) {
    clusters.front().insert(clusters.front().begin(), current.begin(), current.end());
    current.clear();
  }
  close_cluster();

  for (const std::vector<Eigen::Vector2d>& pts : clusters) {
    Eigen::Vector2d centre;
    double radius = 0.0;
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    for (const Eigen::Vector2d& p : pts) mean += p;
    mean /= static_cast<double>(pts.size());
    // A round obstacle bulges toward the laser; a piece of wall (a wall cut short by a
    // shadow fits any circle through its noise) does not: the points' greatest distance from
    // the chord between the first and the last must be a real part of the half chord.
    const Eigen::Vector2d chord = pts.back() - pts.front();
    const double half = 0.5 * chord.norm();
    if (half <= 0.0) continue;
    const Eigen::Vector2d normal = Eigen::Vector2d(-chord.y(), chord.x()) / chord.norm();
    double sagitta = 0.0;
    for (const Eigen::Vector2d& p : pts) {
      sagitta = std::max(sagitta, std::abs((p - pts.front()).dot(normal)));
    }
    if (sagitta < std::max(kMinSagittaM, kMinBulge * half)) continue;
    if (!fit_circle(pts, centre, radius) || radius > params.max_radius_m) continue;
    // A round obstacle's centre lies beyond the points it shows the laser.
    if ((centre - origin).norm() < (mean - origin).norm()) continue;
    out.push_back({centre, std::max(radius, params.min_radius_m)});
  }
  return out;
}

}  // namespace conav::sensing
