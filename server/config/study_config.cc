#include "server/config/study_config.h"

#include <fstream>
#include <iomanip>
#include <set>
#include <sstream>
#include <stdexcept>
#include <type_traits>

#include <yaml-cpp/yaml.h>

#include "server/config/param_fields.h"

namespace conav::config {
namespace {

[[noreturn]] void fail(const std::string& source, const std::string& what) {
  throw std::invalid_argument(source + ": " + what);
}

template <class T>
void read_value(const YAML::Node& node, T& out, const std::string& source,
                const std::string& where) {
  if (!node.IsScalar()) fail(source, where + " must be a single value");
  try {
    if constexpr (std::is_same_v<T, bool>) {
      out = node.as<bool>();
    } else if constexpr (std::is_integral_v<T>) {
      const long long v = node.as<long long>();
      if (v < 0) fail(source, where + " must not be negative, got " + node.Scalar());
      out = static_cast<T>(v);
    } else {
      out = node.as<T>();
    }
  } catch (const YAML::Exception&) {
    const char* kind = std::is_same_v<T, bool> ? "true or false"
                       : std::is_integral_v<T> ? "a whole number"
                                               : "a number";
    fail(source, where + " must be " + kind + ", got '" + node.Scalar() + "'");
  }
}

}  // namespace

sim::StudyParams parse_study_yaml(const std::string& text, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    fail(source, std::string("is not valid YAML: ") + e.what());
  }
  sim::StudyParams params = sim::StudyParams::defaults();
  if (root.IsNull()) return params;  // An empty file: the defaults.
  if (!root.IsMap()) fail(source, "is not a study file: expected a mapping of sections");
  std::set<std::string> sections;
  visit_study_sections(params, [&](const char* section, auto&& visit) {
    sections.insert(section);
    const YAML::Node node = root[section];
    if (!node) return;
    if (!node.IsMap()) fail(source, std::string(section) + " must be a mapping of keys");
    std::set<std::string> keys;
    visit([&](const char* key, auto& field) {
      keys.insert(key);
      if (const YAML::Node v = node[key]) {
        read_value(v, field, source, std::string(section) + "." + key);
      }
    });
    for (const auto& kv : node) {
      const std::string key = kv.first.as<std::string>();
      if (!keys.contains(key)) fail(source, "unknown key '" + key + "' in " + section);
    }
  });
  for (const auto& kv : root) {
    const std::string name = kv.first.as<std::string>();
    if (!sections.contains(name)) {
      fail(source, "unknown section '" + name +
                       "' (sections: arena, dynamic_obstacle, sim, planner, guidance)");
    }
  }
  try {
    sim::validate(params);
  } catch (const std::invalid_argument& e) {
    fail(source, e.what());
  }
  return params;
}

sim::StudyParams load_study_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) fail(path, "cannot be read (missing file or no permission)");
  std::ostringstream text;
  text << in.rdbuf();
  return parse_study_yaml(text.str(), path);
}

nlohmann::json study_params_json(const sim::StudyParams& params) {
  nlohmann::json out = nlohmann::json::object();
  visit_study_sections(params, [&](const char* section, auto&& visit) {
    nlohmann::json& s = out[section];
    s = nlohmann::json::object();
    visit([&](const char* key, const auto& field) { s[key] = field; });
  });
  return out;
}

std::string study_params_yaml(const sim::StudyParams& params) {
  std::ostringstream out;
  out << std::setprecision(17);
  visit_study_sections(params, [&](const char* section, auto&& visit) {
    out << section << ":\n";
    visit([&](const char* key, const auto& field) {
      out << "  " << key << ": ";
      if constexpr (std::is_same_v<std::decay_t<decltype(field)>, bool>) {
        out << (field ? "true" : "false");
      } else {
        out << field;
      }
      out << '\n';
    });
  });
  return out.str();
}

}  // namespace conav::config
