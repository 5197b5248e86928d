#include "server/report/svg_canvas.h"

#include <cmath>
#include <fstream>
#include <stdexcept>

namespace conav::report {

SvgCanvas::SvgCanvas(const geometry::Bounds& world, double pixels_per_m, double margin_px)
    : world_(world), scale_(pixels_per_m), margin_(margin_px) {
  body_.setf(std::ios::fixed);
  body_.precision(1);  // A tenth of a pixel is finer than any screen shows.
}

double SvgCanvas::px(double x_m) const { return margin_ + (x_m - world_.x_min) * scale_; }
double SvgCanvas::py(double y_m) const { return margin_ + (world_.y_max - y_m) * scale_; }

void SvgCanvas::rect(const geometry::Bounds& r, const std::string& style) {
  body_ << "<rect x=\"" << px(r.x_min) << "\" y=\"" << py(r.y_max) << "\" width=\""
        << r.width_m() * scale_ << "\" height=\"" << r.height_m() * scale_ << "\" " << style
        << "/>\n";
}

void SvgCanvas::circle(const Eigen::Vector2d& c, double radius_m, const std::string& style) {
  body_ << "<circle cx=\"" << px(c.x()) << "\" cy=\"" << py(c.y()) << "\" r=\"" << radius_m * scale_
        << "\" " << style << "/>\n";
}

void SvgCanvas::polyline(std::span<const geometry::Pose2> points, const std::string& style) {
  if (points.size() < 2) return;
  body_ << "<polyline points=\"";
  for (const geometry::Pose2& p : points) body_ << px(p.x) << ',' << py(p.y) << ' ';
  body_ << "\" fill=\"none\" " << style << "/>\n";
}

void SvgCanvas::line(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const std::string& style) {
  body_ << "<line x1=\"" << px(a.x()) << "\" y1=\"" << py(a.y()) << "\" x2=\"" << px(b.x())
        << "\" y2=\"" << py(b.y()) << "\" " << style << "/>\n";
}

void SvgCanvas::dot(const Eigen::Vector2d& p, double radius_px, const std::string& fill) {
  body_ << "<circle cx=\"" << px(p.x()) << "\" cy=\"" << py(p.y()) << "\" r=\"" << radius_px
        << "\" fill=\"" << fill << "\"/>\n";
}

void SvgCanvas::cross(const Eigen::Vector2d& p, double size_px, const std::string& stroke) {
  const double x = px(p.x());
  const double y = py(p.y());
  body_ << "<path d=\"M" << x - size_px << ',' << y - size_px << " L" << x + size_px << ','
        << y + size_px << " M" << x - size_px << ',' << y + size_px << " L" << x + size_px << ','
        << y - size_px << "\" stroke=\"" << stroke << "\" stroke-width=\"3\"/>\n";
}

void SvgCanvas::dot_px(const Eigen::Vector2d& p, double radius_px, const std::string& style) {
  body_ << "<circle cx=\"" << px(p.x()) << "\" cy=\"" << py(p.y()) << "\" r=\"" << radius_px
        << "\" " << style << "/>\n";
}

void SvgCanvas::cross_px(const Eigen::Vector2d& p, double size_px, const std::string& style) {
  const double x = px(p.x());
  const double y = py(p.y());
  body_ << "<path d=\"M" << x - size_px << ',' << y - size_px << " L" << x + size_px << ','
        << y + size_px << " M" << x - size_px << ',' << y + size_px << " L" << x + size_px << ','
        << y - size_px << "\" fill=\"none\" " << style << "/>\n";
}

void SvgCanvas::paths(const std::vector<std::vector<geometry::Pose2>>& lines,
                      const std::string& style) {
  body_ << "<path d=\"";
  for (const auto& line : lines) {
    for (std::size_t i = 0; i < line.size(); ++i) {
      body_ << (i == 0 ? 'M' : 'L') << px(line[i].x) << ',' << py(line[i].y) << ' ';
    }
  }
  body_ << "\" fill=\"none\" " << style << "/>\n";
}

void SvgCanvas::text(const Eigen::Vector2d& p, const std::string& text, const std::string& style) {
  body_ << "<text x=\"" << px(p.x()) << "\" y=\"" << py(p.y()) << "\" " << style << ">" << text
        << "</text>\n";
}

void SvgCanvas::image(const Eigen::Vector2d& corner, double width_m, double height_m,
                      double yaw_rad, const std::string& href, const std::string& style) {
  // SVG's y runs down: a turn counter-clockwise in the map is clockwise on the page.
  body_
      << "<image x=\"" << px(corner.x()) << "\" y=\"" << py(corner.y() + height_m) << "\" width=\""
      << width_m * scale_ << "\" height=\"" << height_m * scale_
      << "\" preserveAspectRatio=\"none\" style=\"image-rendering: pixelated\" transform=\"rotate("
      << -yaw_rad * 180.0 / M_PI << " " << px(corner.x()) << " " << py(corner.y()) << ")\" href=\""
      << href << "\" " << style << "/>\n";
}

std::string SvgCanvas::str() const {
  std::ostringstream out;
  out.setf(std::ios::fixed);
  out.precision(2);
  const double w = world_.width_m() * scale_ + 2 * margin_;
  const double h = world_.height_m() * scale_ + 2 * margin_;
  out << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << w << "\" height=\"" << h
      << "\" viewBox=\"0 0 " << w << ' ' << h << "\">\n"
      << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
      << body_.str() << "</svg>\n";
  return out.str();
}

void write_file(const std::string& path, const std::string& content) {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw std::runtime_error("cannot write " + path);
  out << content;
  if (!out.flush()) throw std::runtime_error("cannot write " + path);
}

}  // namespace conav::report
