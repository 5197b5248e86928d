#include "server/config/map_yaml.h"

#include <cmath>
#include <set>
#include <stdexcept>

#include <yaml-cpp/yaml.h>

#include "server/config/yaml_fields.h"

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

}  // namespace

MapDocument parse_map_yaml(const std::string& text, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    fail(source, std::string("is not valid YAML: ") + e.what());
  }
  if (!root.IsMap() || !root["bounds"]) {
    fail(source, "is not a conav map: expected a mapping with 'bounds' (and 'obstacles')");
  }
  reject_unknown_keys(root, {"name", "bounds", "obstacles", "start", "goal", "moving_obstacles"},
                      source, "the map");

  MapDocument doc;
  if (root["name"]) doc.name = detail::scalar_string(root["name"], source, "name");
  const auto b = numbers(root["bounds"], 4, source, "bounds", "[x_min, y_min, x_max, y_max]");
  doc.map.bounds = geometry::Bounds{b[0], b[1], b[2], b[3]};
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
  MapDocument doc = parse_map_yaml(detail::read_file(path), path);
  if (!doc.moving_obstacles.empty()) {
    fail(path,
         "moving_obstacles belong in a simulated world (conav-sim-robot --world), not in "
         "a planning map");
  }
  return doc;
}

MapDocument load_world_file(const std::string& path) {
  return parse_map_yaml(detail::read_file(path), path);
}

}  // namespace conav::config
