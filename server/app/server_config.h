#pragma once

#include <string>

#include "server/session/session_manager.h"

namespace conav::app {

/// conav-server's settings (deploy/server.yaml documents each):
///   listen, metrics_listen (empty: no metrics), log_level (trace|debug|info|warn|error),
///   server: {planner_threads, pilot_timeout_s, max_sessions, max_tree_nodes},
///   planner: {...}, guidance: {...} (the keys of deploy/study.yaml's sections).
struct ServerConfig {
  std::string listen = "127.0.0.1:50051";
  std::string metrics_listen = "127.0.0.1:9464";
  std::string log_level = "info";
  session::ServerParams params;
};

/// The defaults: the study's planner and guidance constants, 2,000-node trees.
ServerConfig default_server_config();

/// @throws std::invalid_argument "SOURCE: what is wrong" for unknown keys, mistyped or
///   out-of-range values.
ServerConfig parse_server_config(const std::string& text, const std::string& source);
ServerConfig load_server_config(const std::string& path);

}  // namespace conav::app
