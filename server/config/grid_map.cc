#include "server/config/grid_map.h"

#include "server/core/geometry/distance_field.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>

namespace conav::config {
namespace {

[[noreturn]] void fail(const std::string& source, const std::string& what) {
  throw std::invalid_argument(source + ": " + what);
}

}  // namespace

geometry::OccupancyGrid grid_from_image(const MapImage& image, const MapServerFields& f,
                                        const std::string& source) {
  for (const auto& [name, v] :
       {std::pair{"occupied_thresh", f.occupied_thresh}, std::pair{"free_thresh", f.free_thresh}}) {
    if (!(std::isfinite(v) && v >= 0.0 && v <= 1.0)) {
      fail(source, std::string(name) + " must be in [0, 1], got " + std::to_string(v));
    }
  }
  if (!(f.free_thresh < f.occupied_thresh)) {
    fail(source, "free_thresh (" + std::to_string(f.free_thresh) +
                     ") must be below occupied_thresh (" + std::to_string(f.occupied_thresh) + ")");
  }
  geometry::OccupancyGrid g;
  g.width = image.width;
  g.height = image.height;
  g.resolution_m = f.resolution_m;
  g.origin = f.origin;
  g.unknown_free = f.unknown_free;
  g.cells.resize(static_cast<std::size_t>(image.width) * image.height);
  const auto channels = static_cast<std::size_t>(image.channels);
  for (std::uint32_t row = 0; row < image.height; ++row) {
    const std::uint32_t y = image.height - 1 - row;  // The image's top is the map's top.
    for (std::uint32_t x = 0; x < image.width; ++x) {
      const std::size_t at = (static_cast<std::size_t>(row) * image.width + x) * channels;
      unsigned sum = 0;
      for (std::size_t c = 0; c < channels; ++c) sum += image.pixels[at + c];
      const double shade = static_cast<double>(sum) / static_cast<double>(channels);
      std::uint8_t& cell = g.cells[g.index(x, y)];
      if (f.mode == MapServerFields::Mode::kRaw) {
        const auto v = static_cast<unsigned>(std::lround(shade));
        if (v > 100 && v != geometry::OccupancyGrid::kUnknown) {
          fail(source, "mode raw: pixel (" + std::to_string(x) + ", " + std::to_string(row) +
                           ") is " + std::to_string(v) + "; raw pixels are 0-100 or 255 (unknown)");
        }
        cell = static_cast<std::uint8_t>(v);
        continue;
      }
      const double p = f.negate ? shade / 255.0 : (255.0 - shade) / 255.0;
      if (p > f.occupied_thresh) {
        cell = geometry::OccupancyGrid::kOccupied;
      } else if (p < f.free_thresh) {
        cell = 0;
      } else if (f.mode == MapServerFields::Mode::kScale) {
        cell = static_cast<std::uint8_t>(
            std::lround(99.0 * (p - f.free_thresh) / (f.occupied_thresh - f.free_thresh)));
      } else {
        cell = geometry::OccupancyGrid::kUnknown;
      }
    }
  }
  try {
    geometry::validate_grid(g);
  } catch (const std::invalid_argument& e) {
    fail(source, e.what());
  }
  return g;
}

void write_map_server(const geometry::Map& map, const std::string& name,
                      const std::string& yaml_path, const std::string& pgm_path) {
  if (!map.grid) throw std::invalid_argument("map '" + name + "' has no grid to write as a PGM");
  const geometry::OccupancyGrid& g = map.grid->grid();
  const std::vector<geometry::Circle>& obstacles = map.obstacles;
  bool trinary = true;
  for (std::uint8_t v : g.cells) {
    trinary &=
        v == 0 || v == geometry::OccupancyGrid::kOccupied || v == geometry::OccupancyGrid::kUnknown;
  }
  MapImage img;
  img.width = g.width;
  img.height = g.height;
  img.pixels.resize(g.cells.size());
  for (std::uint32_t row = 0; row < g.height; ++row) {
    const std::uint32_t y = g.height - 1 - row;
    for (std::uint32_t x = 0; x < g.width; ++x) {
      const std::uint8_t v = g.cells[g.index(x, y)];
      // Trinary as map_saver writes it; read back with the thresholds below, 0 is
      // p = 1 (occupied), 254 p = 0.004 (free), 205 p = 0.196 (between: unknown).
      std::uint8_t px = v;
      if (trinary) px = v == 0 ? 254 : v == geometry::OccupancyGrid::kOccupied ? 0 : 205;
      img.pixels[static_cast<std::size_t>(row) * g.width + x] = px;
    }
  }
  write_pgm(pgm_path, img);
  namespace fs = std::filesystem;
  const fs::path yaml_dir = fs::absolute(yaml_path).parent_path();
  const fs::path pgm = fs::absolute(pgm_path);
  const std::string image = pgm.parent_path() == yaml_dir ? pgm.filename().string() : pgm.string();
  std::ostringstream y;
  y << std::setprecision(17);
  if (!name.empty()) y << "name: " << name << "\n";
  y << "image: " << image << "\n"
    << "mode: " << (trinary ? "trinary" : "raw") << "\n"
    << "resolution: " << g.resolution_m << "\n"
    << "origin: [" << g.origin.x << ", " << g.origin.y << ", " << g.origin.theta << "]\n"
    << "negate: 0\n"
    << "occupied_thresh: 0.65\n"
    << "free_thresh: 0.1\n";
  if (g.unknown_free) y << "unknown: free\n";
  const geometry::Bounds e = g.extent(), &b = map.bounds;
  if (b.x_min != e.x_min || b.y_min != e.y_min || b.x_max != e.x_max || b.y_max != e.y_max) {
    y << "bounds: [" << b.x_min << ", " << b.y_min << ", " << b.x_max << ", " << b.y_max << "]\n";
  }
  if (!obstacles.empty()) {
    y << "obstacles:\n";
    for (const geometry::Circle& c : obstacles) {
      y << "  - {x: " << c.center.x() << ", y: " << c.center.y() << ", r: " << c.radius_m << "}\n";
    }
  }
  std::ofstream out(yaml_path, std::ios::trunc);
  out << y.str();
  out.close();
  if (!out) throw std::runtime_error(yaml_path + ": cannot be written");
}

}  // namespace conav::config
