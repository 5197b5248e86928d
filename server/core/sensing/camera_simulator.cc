#include "server/core/sensing/camera_simulator.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "server/core/sensing/scan_simulator.h"

namespace conav::sensing {
namespace {

struct Colour {
  double r, g, b;
};
constexpr Colour kSky{150, 190, 230};
constexpr Colour kFloor{95, 90, 80};
constexpr Colour kWall{200, 200, 195};
constexpr Colour kCell{150, 110, 70};
constexpr Colour kCircle{200, 50, 40};

void put(std::uint8_t* px, const Colour& c, double light) {
  px[0] = static_cast<std::uint8_t>(std::clamp(c.r * light, 0.0, 255.0));
  px[1] = static_cast<std::uint8_t>(std::clamp(c.g * light, 0.0, 255.0));
  px[2] = static_cast<std::uint8_t>(std::clamp(c.b * light, 0.0, 255.0));
}

/// Bit `i` (0: the most significant) of the strip's 128 blocks: the stamp, then its complement.
bool strip_bit(std::uint64_t stamp, int i) {
  const bool bit = ((stamp >> (63 - (i % 64))) & 1u) != 0;
  return i < 64 ? bit : !bit;
}

}  // namespace

RgbImage render_camera(std::span<const geometry::Circle> circles, const geometry::Bounds& walls,
                       const geometry::Pose2& camera, const CameraModel& m,
                       const geometry::OccupancyGrid* grid) {
  if (m.width < kStripWidthPx || m.height < 2 * kStripHeightPx || m.width > 4096 ||
      m.height > 4096 || !(m.hfov_rad > 0.0 && m.hfov_rad < std::numbers::pi) ||
      !(m.height_m > 0.0) || !(m.max_range_m > 0.0)) {
    throw std::invalid_argument(
        "camera model out of range (at least 256 x 64 pixels, a field "
        "of view in (0, pi), a positive height and range)");
  }
  RgbImage img;
  img.width = m.width;
  img.height = m.height;
  img.rgb.resize(static_cast<std::size_t>(m.width) * static_cast<std::size_t>(m.height) * 3);
  const double focal = 0.5 * m.width / std::tan(0.5 * m.hfov_rad);
  const double horizon = 0.5 * m.height;
  const Eigen::Vector2d o = camera.position();
  for (int x = 0; x < m.width; ++x) {
    // Column x looks this far left of the heading (the image's left is the robot's left).
    const double a = std::atan((0.5 * m.width - (x + 0.5)) / focal);
    const Eigen::Vector2d d(std::cos(camera.theta + a), std::sin(camera.theta + a));
    double t = std::min(ray_walls(o, d, walls), m.max_range_m);
    const Colour* what = &kWall;
    double height = m.wall_height_m;
    for (const geometry::Circle& c : circles) {
      if (const double tc = ray_circle(o, d, c); tc < t) {
        t = tc;
        what = &kCircle;
        height = m.obstacle_height_m;
      }
    }
    if (grid != nullptr) {
      if (const double tg = ray_grid(*grid, o, d, t); tg < t) {
        t = tg;
        what = &kCell;
        height = m.wall_height_m;
      }
    }
    // Along the optical axis: straight walls stay straight.
    const double depth = std::max(t * std::cos(a), 1e-3);
    const double top = horizon - focal * (height - m.height_m) / depth;
    const double bottom = horizon + focal * m.height_m / depth;
    const double light = 1.0 / (1.0 + 0.08 * t);
    for (int y = 0; y < m.height; ++y) {
      const double row = y + 0.5;
      std::uint8_t* px = img.at(x, y);
      if (row >= top && row <= bottom) {
        put(px, *what, light);
      } else if (row < horizon) {
        put(px, kSky, 1.0);
      } else {
        // The floor darkens towards the horizon, so distance reads on it too.
        put(px, kFloor, 0.6 + 0.4 * (row - horizon) / (m.height - horizon));
      }
    }
  }
  return img;
}

void paint_time_strip(RgbImage& image, std::uint64_t stamp_us) {
  for (int i = 0; i < 128; ++i) {
    const std::uint8_t v = strip_bit(stamp_us, i) ? 255 : 0;
    const int bx = (i % 32) * kStripBlockPx, by = (i / 32) * kStripBlockPx;
    for (int y = by; y < by + kStripBlockPx; ++y) {
      for (int x = bx; x < bx + kStripBlockPx; ++x) {
        std::uint8_t* px = image.at(x, y);
        px[0] = px[1] = px[2] = v;
      }
    }
  }
}

std::optional<std::uint64_t> read_time_strip(const RgbImage& image) {
  if (image.width < kStripWidthPx || image.height < kStripHeightPx) return std::nullopt;
  bool bits[128];
  for (int i = 0; i < 128; ++i) {
    // The block's middle 4 x 4 pixels: compression blurs its edges, not its centre.
    const int bx = (i % 32) * kStripBlockPx + 2, by = (i / 32) * kStripBlockPx + 2;
    int sum = 0;
    for (int y = by; y < by + 4; ++y) {
      for (int x = bx; x < bx + 4; ++x) {
        const std::uint8_t* px = image.at(x, y);
        sum += px[0] + px[1] + px[2];
      }
    }
    bits[i] = sum > 16 * 3 * 128;
  }
  std::uint64_t stamp = 0;
  for (int i = 0; i < 64; ++i) {
    if (bits[i] == bits[64 + i]) return std::nullopt;
    stamp = (stamp << 1) | (bits[i] ? 1u : 0u);
  }
  return stamp;
}

}  // namespace conav::sensing
