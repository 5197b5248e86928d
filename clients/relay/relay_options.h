#pragma once

#include <string>

#include <CLI/CLI.hpp>

#include "clients/relay/link_relay.h"

namespace conav::clients {

/// conav-relay's command line: where it listens, where it forwards, and the link's faults.
struct RelayOptions {
  std::string listen = "127.0.0.1:0", target;
  Impairment impairment;
};

void add_relay_flags(CLI::App& app, RelayOptions& o);
/// What is wrong with flags that parsed (jitter past the delay, half a cut); "" when nothing.
std::string relay_options_problem(const RelayOptions& o);

}  // namespace conav::clients
