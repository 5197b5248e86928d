#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "clients/common/connection.h"
#include "clients/common/percentiles.h"

namespace conav::load {

/// conav-load's settings (its command line).
struct LoadSettings {
  clients::ConnectionOptions connection;
  std::string echo_server;  ///< A running serve-echo; empty: start one.
  std::size_t sessions = 1, rounds = 1;
  double rate_hz = 1000.0, duration_s = 5.0;
  std::uint32_t plan_nodes = 0;  ///< A tree this big planned during the first round; 0: none.
  bool no_echo = false, json = false;
};

/// One round's figures, over all its streams.
struct Round {
  std::uint64_t sent = 0, received = 0, late = 0;
  clients::Percentiles p;
};

/// Every round of a run, server and echo alternating (A B A B: the same generator for both).
struct LoadRun {
  std::vector<Round> server, echo;
  double plan_wait_s = -1.0;  ///< How long the big tree took, when one was planned.
};

/// Runs the rounds `s` asks for. @throws std::runtime_error when a session cannot be made.
LoadRun run_rounds(const LoadSettings& s);

/// Prints the run (JSON with --json, else a table); 0 when every command was answered.
int report(const LoadSettings& s, const LoadRun& run);

}  // namespace conav::load
