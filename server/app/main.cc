// conav-server: maps, sessions and RRT* trees; guidance over gRPC. The command line and the
// config (server_flags), the running parts (ServerRuntime), and this thread waiting for a
// signal while it runs the once-a-second housekeeping.
#include <csignal>
#include <cstdio>

#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>

#include "server/app/server_flags.h"
#include "server/app/server_runtime.h"
#include "server/core/planning/plan_tree.h"

int main(int argc, char** argv) {
  CLI::App cli{"conav-server: planning and haptic guidance for human-robot co-navigation"};
  conav::app::ServerFlags flags;
  conav::app::add_server_flags(cli, flags);
  try {
    cli.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return cli.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "conav-server: error: %s (see --help)\n", e.what());
    return 2;
  }
  // Signals are taken by sigwait below, on this thread only: block them before any thread.
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);
  std::unique_ptr<conav::app::ServerRuntime> server;
  try {
    conav::app::ServerConfig config = conav::app::resolve_config(flags);
    spdlog::set_level(spdlog::level::from_str(config.log_level));
    conav::planning::silence_planner_info_logs();
    server = std::make_unique<conav::app::ServerRuntime>(std::move(config));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "conav-server: error: %s\n", e.what());
    return 2;
  }
  int sig = -1;
  const timespec second{1, 0};
  while ((sig = sigtimedwait(&signals, nullptr, &second)) < 0) server->housekeeping();
  spdlog::info("signal {}: stopping robots, ending streams", sig);
  server->stop();
  spdlog::info("stopped");
  return 0;
}
