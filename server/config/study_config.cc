#include "server/config/study_config.h"

#include <iomanip>
#include <set>
#include <sstream>
#include <stdexcept>
#include <type_traits>

#include <yaml-cpp/yaml.h>

#include "server/config/param_fields.h"
#include "server/config/yaml_fields.h"

namespace conav::config {
using detail::fail;

sim::StudyParams parse_study_yaml(const std::string& text, const std::string& source) {
  const YAML::Node root = detail::load_mapping(text, source, "a study file");
  sim::StudyParams params = sim::StudyParams::defaults();
  std::set<std::string> sections;
  visit_study_sections(params, [&](const char* section, auto&& visit) {
    sections.insert(section);
    detail::read_section(root[section], section, visit, source);
  });
  for (const auto& kv : root) {
    const std::string name = detail::key_of(kv.first, source, "the study config");
    if (!sections.contains(name)) {
      fail(source, "unknown section '" + name +
                       "' (sections: arena, dynamic_obstacle, sim, planner, guidance, robot)");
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
  return parse_study_yaml(detail::read_file(path), path);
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
