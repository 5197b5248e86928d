// conav-mock: N virtual pilots with simulated robots, driving sessions to the goal through a
// real conav-server.
#include <cstdio>

#include <CLI/CLI.hpp>

#include "clients/common/command_line.h"
#include "clients/common/connection.h"
#include "clients/mock/mock_report.h"
#include "clients/mock/mock_session.h"

int main(int argc, char** argv) {
  CLI::App app{"conav-mock: virtual pilots and simulated robots on a conav-server"};
  std::string scenario_name = "default", svg;
  conav::clients::ConnectionOptions connection;
  std::size_t sessions = 1;
  bool json = false;
  conav::mock::MockOptions options;
  conav::clients::add_connection_flags(app, connection);
  app.add_option("--sessions", sessions, "Sessions at once")
      ->capture_default_str()
      ->check(CLI::Range(std::size_t{1}, std::size_t{256}));
  app.add_option("--seed", options.seed, "Planner seed")->capture_default_str();
  app.add_option("--scenario", scenario_name, "Built-in scenario: default, trap")
      ->capture_default_str();
  app.add_option("--nodes", options.nodes, "Tree size (0: the server's)");
  app.add_option("--svg", svg, "Write a figure of session 0's run");
  app.add_flag("--json", json, "Print JSON");
  if (const auto code = conav::clients::parse_command_line(app, argc, argv, "conav-mock")) {
    return *code;
  }
  conav::geometry::Scenario scenario;
  std::shared_ptr<grpc::Channel> channel;
  try {
    scenario = conav::geometry::builtin_scenario(scenario_name);
    channel = conav::clients::connect(connection);
    options.api_key = connection.api_key;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "conav-mock: error: %s\n", e.what());
    return 2;
  }
  auto stub = conav::v1::CoNav::NewStub(channel);

  try {
    const auto results =
        conav::mock::run_mock_sessions(*stub, scenario, options, sessions, !svg.empty(), json);
    return conav::mock::report_mock(results, scenario, svg, json);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "conav-mock: error: %s\n", e.what());
    return 2;
  }
}
