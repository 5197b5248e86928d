#include "server/config/map_yaml.h"

#include <fstream>
#include <set>
#include <sstream>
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
  reject_unknown_keys(root, {"name", "bounds", "obstacles", "start", "goal"}, source, "the map");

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
  std::ifstream in(path);
  if (!in) fail(path, "cannot be read (missing file or no permission)");
  std::ostringstream text;
  text << in.rdbuf();
  return parse_map_yaml(text.str(), path);
}

}  // namespace conav::config
