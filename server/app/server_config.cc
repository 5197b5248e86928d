#include "server/app/server_config.h"

#include <set>

#include "server/config/param_fields.h"
#include "server/config/yaml_fields.h"
#include "server/core/sim/study_params.h"

namespace conav::app {

using config::detail::fail;

ServerConfig default_server_config() {
  ServerConfig c;
  const sim::StudyParams study = sim::StudyParams::defaults();
  c.params.planner = study.planner;
  c.params.guidance = study.guidance;
  return c;
}

ServerConfig parse_server_config(const std::string& text, const std::string& source) {
  const YAML::Node root = config::detail::load_mapping(text, source, "a server config");
  ServerConfig c = default_server_config();
  const std::set<std::string> known{"listen", "metrics_listen", "log_level",
                                    "server", "planner",        "guidance"};
  for (const auto& kv : root) {
    const std::string key = kv.first.as<std::string>();
    if (!known.contains(key)) fail(source, "unknown key '" + key + "'");
  }
  for (auto [key, field] :
       {std::pair{"listen", &c.listen}, std::pair{"metrics_listen", &c.metrics_listen},
        std::pair{"log_level", &c.log_level}}) {
    if (const YAML::Node v = root[key]) {
      if (!v.IsScalar()) fail(source, std::string(key) + " must be a string");
      *field = v.Scalar();
    }
  }
  static const std::set<std::string> levels{"trace", "debug", "info", "warn", "error"};
  if (!levels.contains(c.log_level)) {
    fail(source, "log_level must be trace, debug, info, warn or error, got '" + c.log_level + "'");
  }
  session::ServerParams& p = c.params;
  config::detail::read_section(
      root["server"], "server",
      [&](auto&& f) {
        f("planner_threads", p.planner_threads);
        f("pilot_timeout_s", p.pilot_timeout_s);
        f("max_sessions", p.max_sessions);
        f("max_tree_nodes", p.max_tree_nodes);
      },
      source);
  config::detail::read_section(
      root["planner"], "planner", [&](auto&& f) { config::visit_planner_params(p.planner, f); },
      source);
  config::detail::read_section(
      root["guidance"], "guidance", [&](auto&& f) { config::visit_guidance_params(p.guidance, f); },
      source);
  try {
    session::validate(p);
  } catch (const std::invalid_argument& e) {
    fail(source, e.what());
  }
  return c;
}

ServerConfig load_server_config(const std::string& path) {
  return parse_server_config(config::detail::read_file(path), path);
}

}  // namespace conav::app
