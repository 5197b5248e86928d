#pragma once

#include <span>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "server/core/geometry/map.h"
#include "server/core/geometry/pose2.h"

namespace conav::report {

/// A minimal SVG writer in world coordinates (metres, y up). Styles are raw SVG attributes,
/// e.g. `fill="none" stroke="#1f77b4" stroke-width="0.6"`; widths are in pixels.
class SvgCanvas {
 public:
  /// A canvas showing `world` at `pixels_per_m`, with `margin_px` around it.
  SvgCanvas(const geometry::Bounds& world, double pixels_per_m, double margin_px = 20.0);

  void rect(const geometry::Bounds& r, const std::string& style);
  void circle(const Eigen::Vector2d& center, double radius_m, const std::string& style);
  void polyline(std::span<const geometry::Pose2> points, const std::string& style);
  void line(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const std::string& style);
  /// A filled dot of `radius_px` pixels.
  void dot(const Eigen::Vector2d& p, double radius_px, const std::string& fill);
  /// An x mark of half-size `size_px` pixels.
  void cross(const Eigen::Vector2d& p, double size_px, const std::string& stroke);
  /// A circle of `radius_px` pixels, with `style`.
  void dot_px(const Eigen::Vector2d& p, double radius_px, const std::string& style);
  /// An x mark of half-size `size_px` pixels, with `style` (its stroke).
  void cross_px(const Eigen::Vector2d& p, double size_px, const std::string& style);
  /// Several polylines as one <path> (a tree's thousands of edges in one element).
  void paths(const std::vector<std::vector<geometry::Pose2>>& lines, const std::string& style);
  void text(const Eigen::Vector2d& p, const std::string& text, const std::string& style);
  /// An image (`href`, a URI) filling the rectangle `width_m` x `height_m` whose bottom-left
  /// corner is `corner`, turned by `yaw_rad` about it (a grid's frame), cells kept sharp.
  void image(const Eigen::Vector2d& corner, double width_m, double height_m, double yaw_rad,
             const std::string& href, const std::string& style);

  /// The finished document.
  std::string str() const;

 private:
  double px(double x_m) const;
  double py(double y_m) const;

  geometry::Bounds world_;
  double scale_;
  double margin_;
  std::ostringstream body_;
};

/// Writes `content` to `path`.
/// @throws std::runtime_error naming the path when it cannot be written.
void write_file(const std::string& path, const std::string& content);

}  // namespace conav::report
