#pragma once

#include <string>

#include <CLI/CLI.hpp>

#include "server/app/server_config.h"

namespace conav::app {

/// conav-server's command line: a config file and what overrides it.
struct ServerFlags {
  std::string config_file, listen, metrics_listen, store_url, http_listen, foxglove_listen;
};

void add_server_flags(CLI::App& app, ServerFlags& flags);

/// The config file's settings (the defaults without one), then the flags over them ('off'
/// turns the metrics and the page off, 'memory' the store), the replica named after the host
/// when nothing names it; checked for serving as it stands (insecure_reason).
/// @throws std::invalid_argument with what is wrong, for the one line of the error.
ServerConfig resolve_config(const ServerFlags& flags);

}  // namespace conav::app
