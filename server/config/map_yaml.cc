#include "server/config/map_yaml.h"

#include <cmath>
#include <filesystem>
#include <memory>
#include <set>
#include <stdexcept>

#include <yaml-cpp/yaml.h>

#include "server/config/grid_map.h"
#include "server/config/yaml_fields.h"
#include "server/core/geometry/distance_field.h"

namespace conav::config {
namespace {

[[noreturn]] void fail(const std::string& source, const std::string& what) {
  throw std::invalid_argument(source + ": " + what);
}

double number(const YAML::Node& node, const std::string& source, const std::string& field) {
  if (!node.IsScalar()) fail(source, field + " must be a number");
  try {
    return node.as<double>();
  } catch (const YAML::Exception&) {
    fail(source, field + " must be a number, got '" + node.Scalar() + "'");
  }
}

std::vector<double> numbers(const YAML::Node& node, std::size_t count, const std::string& source,
                            const std::string& field, const std::string& layout) {
  if (!node.IsSequence() || node.size() != count) {
    fail(source, field + " must be a list of " + std::to_string(count) + " numbers " + layout);
  }
  std::vector<double> out;
  for (std::size_t i = 0; i < count; ++i) {
    out.push_back(number(node[i], source, field + "[" + std::to_string(i) + "]"));
  }
  return out;
}

geometry::Pose2 pose(const YAML::Node& node, const std::string& source, const std::string& field) {
  const auto v = numbers(node, 3, source, field, "[x_m, y_m, theta_rad]");
  return geometry::Pose2{v[0], v[1], v[2]};
}

void reject_unknown_keys(const YAML::Node& node, const std::set<std::string>& known,
                         const std::string& source, const std::string& where) {
  for (const auto& kv : node) {
    const std::string key = detail::key_of(kv.first, source, "the map");
    if (!known.contains(key)) {
      std::string list;
      for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
      fail(source, "unknown key '" + key + "' in " + where + " (known: " + list + ")");
    }
  }
}

sensing::ShuttlingCircle shuttling_circle(const YAML::Node& o, const std::string& source,
                                          std::size_t i) {
  const std::string where = "moving_obstacles[" + std::to_string(i) + "]";
  const std::set<std::string> keys{"x", "y", "r", "vx", "vy", "span_m"};
  if (!o.IsMap()) fail(source, where + " must be a mapping {x, y, r, vx, vy, span_m}");
  reject_unknown_keys(o, keys, source, where);
  for (const auto& k : keys) {
    if (!o[k]) fail(source, where + " needs " + k + " (known: r, span_m, vx, vy, x, y)");
  }
  sensing::ShuttlingCircle c;
  c.start = geometry::Circle{
      Eigen::Vector2d(number(o["x"], source, where + ".x"), number(o["y"], source, where + ".y")),
      number(o["r"], source, where + ".r")};
  c.velocity_mps = Eigen::Vector2d(number(o["vx"], source, where + ".vx"),
                                   number(o["vy"], source, where + ".vy"));
  c.span_m = number(o["span_m"], source, where + ".span_m");
  if (!c.start.center.allFinite() || !std::isfinite(c.start.radius_m) || c.start.radius_m <= 0.0) {
    fail(source, where + " needs a finite centre and a radius > 0");
  }
  if (!c.velocity_mps.allFinite() || c.velocity_mps.norm() > 5.0) {
    fail(source, where + ": the speed must be finite and at most 5 m/s");
  }
  if (!std::isfinite(c.span_m) || c.span_m < 0.0) {
    fail(source, where + ".span_m must be finite and >= 0");
  }
  return c;
}

bool flag(const YAML::Node& node, const std::string& source, const std::string& field) {
  const std::string v = detail::scalar_string(node, source, field);
  if (v == "0" || v == "false") return false;
  if (v == "1" || v == "true") return true;
  fail(source, field + " must be 0 or 1 (or false, true), got '" + v + "'");
}

/// The map_server keys of `root`: the image read, thresholded, and its distance field.
std::shared_ptr<const geometry::DistanceField> grid_of(const YAML::Node& root,
                                                       const std::string& source,
                                                       const std::string& base_dir) {
  MapServerFields f;
  f.image = detail::scalar_string(root["image"], source, "image");
  if (!root["resolution"]) fail(source, "a map with an image needs resolution (m a cell)");
  f.resolution_m = number(root["resolution"], source, "resolution");
  if (!root["origin"]) fail(source, "a map with an image needs origin: [x, y, yaw]");
  f.origin = pose(root["origin"], source, "origin");
  if (root["occupied_thresh"]) {
    f.occupied_thresh = number(root["occupied_thresh"], source, "occupied_thresh");
  }
  if (root["free_thresh"]) f.free_thresh = number(root["free_thresh"], source, "free_thresh");
  if (root["negate"]) f.negate = flag(root["negate"], source, "negate");
  if (root["mode"]) {
    const std::string m = detail::scalar_string(root["mode"], source, "mode");
    if (m == "trinary") {
      f.mode = MapServerFields::Mode::kTrinary;
    } else if (m == "scale") {
      f.mode = MapServerFields::Mode::kScale;
    } else if (m == "raw") {
      f.mode = MapServerFields::Mode::kRaw;
    } else {
      fail(source, "mode must be trinary, scale or raw, got '" + m + "'");
    }
  }
  if (root["unknown"]) {
    const std::string u = detail::scalar_string(root["unknown"], source, "unknown");
    if (u != "free" && u != "occupied") {
      fail(source, "unknown must be free or occupied, got '" + u + "'");
    }
    f.unknown_free = u == "free";
  }
  if (!(std::isfinite(f.resolution_m) && f.resolution_m >= 0.001 && f.resolution_m <= 10.0)) {
    fail(source, "resolution must be in [0.001, 10] m, got " + std::to_string(f.resolution_m));
  }
  const std::filesystem::path image = std::filesystem::path(f.image).is_absolute()
                                          ? std::filesystem::path(f.image)
                                          : std::filesystem::path(base_dir) / f.image;
  const MapImage img = read_map_image(image.string(), geometry::kMaxGridCells);
  return std::make_shared<geometry::DistanceField>(grid_from_image(img, f, source));
}

}  // namespace

MapDocument parse_map_yaml(const std::string& text, const std::string& source,
                           const std::string& base_dir) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    fail(source, std::string("is not valid YAML: ") + e.what());
  }
  const bool grid = root.IsMap() && root["image"];
  if (!root.IsMap() || (!root["bounds"] && !grid)) {
    fail(source,
         "is not a conav map: expected a mapping with 'bounds' (and 'obstacles'), or a "
         "map_server map with 'image'");
  }
  std::set<std::string> keys{"name", "bounds", "obstacles", "start", "goal", "moving_obstacles"};
  if (grid) {
    keys.insert({"image", "resolution", "origin", "occupied_thresh", "free_thresh", "negate",
                 "mode", "unknown"});
  }
  reject_unknown_keys(root, keys, source, "the map");

  MapDocument doc;
  if (root["name"]) doc.name = detail::scalar_string(root["name"], source, "name");
  if (grid) {
    doc.map.grid = grid_of(root, source, base_dir);
    doc.map.bounds = doc.map.grid->grid().extent();
  }
  if (root["bounds"]) {
    const auto b = numbers(root["bounds"], 4, source, "bounds", "[x_min, y_min, x_max, y_max]");
    doc.map.bounds = geometry::Bounds{b[0], b[1], b[2], b[3]};
  }
  if (const YAML::Node obstacles = root["obstacles"]) {
    if (!obstacles.IsSequence()) fail(source, "obstacles must be a list of {x, y, r}");
    for (std::size_t i = 0; i < obstacles.size(); ++i) {
      const YAML::Node o = obstacles[i];
      const std::string where = "obstacles[" + std::to_string(i) + "]";
      if (!o.IsMap() || !o["x"] || !o["y"] || !o["r"]) {
        fail(source, where + " must be a mapping {x: m, y: m, r: m}");
      }
      reject_unknown_keys(o, {"x", "y", "r"}, source, where);
      doc.map.obstacles.push_back(
          geometry::Circle{Eigen::Vector2d(number(o["x"], source, where + ".x"),
                                           number(o["y"], source, where + ".y")),
                           number(o["r"], source, where + ".r")});
    }
  }
  if (const YAML::Node moving = root["moving_obstacles"]) {
    if (!moving.IsSequence())
      fail(source, "moving_obstacles must be a list of {x, y, r, vx, vy, span_m}");
    for (std::size_t i = 0; i < moving.size(); ++i) {
      doc.moving_obstacles.push_back(shuttling_circle(moving[i], source, i));
    }
  }
  if (root["start"]) doc.start = pose(root["start"], source, "start");
  if (root["goal"]) doc.goal = pose(root["goal"], source, "goal");
  try {
    geometry::validate_map(doc.map);
  } catch (const std::invalid_argument& e) {
    fail(source, e.what());
  }
  return doc;
}

MapDocument load_map_file(const std::string& path) {
  MapDocument doc = parse_map_yaml(detail::read_file(path), path,
                                   std::filesystem::path(path).parent_path().string());
  if (!doc.moving_obstacles.empty()) {
    fail(path,
         "moving_obstacles belong in a simulated world (conav-sim-robot --world), not in "
         "a planning map");
  }
  return doc;
}

MapDocument load_world_file(const std::string& path) {
  return parse_map_yaml(detail::read_file(path), path,
                        std::filesystem::path(path).parent_path().string());
}

}  // namespace conav::config
