// conav-load: N sessions streaming paced pilot commands, each reply's round trip measured,
// in rounds that alternate with the same load against a bare gRPC echo of the same messages,
// itself a process of its own (conav-load serve-echo), so both are measured alike
// (load_rounds: the rounds and their report; echo_server: the echo).
#include <cstdio>

#include <CLI/CLI.hpp>

#include "clients/common/command_line.h"
#include "clients/load/echo_server.h"
#include "clients/load/load_rounds.h"

int main(int argc, char** argv) {
  CLI::App app{"conav-load: pilot-stream round trips under load, against a bare echo process"};
  conav::load::LoadSettings s;
  conav::clients::add_connection_flags(app, s.connection);
  app.add_option("--echo-server", s.echo_server,
                 "A running `conav-load serve-echo` to compare with; default: start one");
  app.add_flag("--no-echo", s.no_echo, "Measure the server only");
  app.add_option("--rounds", s.rounds, "Rounds of each, alternating server and echo")
      ->capture_default_str()
      ->check(CLI::Range(std::size_t{1}, std::size_t{100}));
  app.add_option("--sessions", s.sessions, "Streams at once")
      ->capture_default_str()
      ->check(CLI::Range(std::size_t{1}, std::size_t{256}));
  app.add_option("--rate-hz", s.rate_hz, "Commands per second per stream")
      ->capture_default_str()
      ->check(CLI::Range(1.0, 20000.0));
  app.add_option("--duration-s", s.duration_s, "Seconds of load per round")
      ->capture_default_str()
      ->check(CLI::Range(0.1, 3600.0));
  app.add_option("--plan-nodes", s.plan_nodes,
                 "During the first round, plan a tree of this many nodes for a new session");
  app.add_flag("--json", s.json, "Print JSON");
  std::string echo_listen = "127.0.0.1:0";
  CLI::App* serve = app.add_subcommand("serve-echo", "Run the bare echo service, until a signal");
  serve->add_option("--listen", echo_listen, "Address host:port (port 0: any free port)")
      ->capture_default_str();
  if (const auto code = conav::clients::parse_command_line(app, argc, argv, "conav-load")) {
    return *code;
  }
  try {
    if (serve->parsed()) return conav::load::serve_echo(echo_listen);
    return conav::load::report(s, conav::load::run_rounds(s));
  } catch (const std::exception& ex) {
    std::fprintf(stderr, "conav-load: error: %s\n", ex.what());
    return 2;
  }
}
