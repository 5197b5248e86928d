// conav-sim-haptic: a simulated haptic device as a process of its own, speaking the UDP link:
// it sends stylus samples to a station at the device's rate and renders the forces it gets.
#include <csignal>
#include <cstdio>
#include <thread>

#include <CLI/CLI.hpp>

#include "clients/common/command_line.h"

#include "clients/sim_haptic/sim_stylus.h"

namespace {
std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop = true; }
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"conav-sim-haptic: a simulated stylus on the UDP haptic link"};
  std::string station = "127.0.0.1:47000", local = "127.0.0.1:0";
  int rate_hz = 1000;
  std::string transport = "udp";
  app.add_option("--transport", transport,
                 "udp, or dds (PoseStamped on /phantom/pose, "
                 "WrenchStamped from /phantom/force_feedback)")
      ->capture_default_str()
      ->check(CLI::IsMember({"udp", "dds"}));
  app.add_option("--station", station, "conav-station's UDP address")->capture_default_str();
  app.add_option("--listen", local, "This device's UDP address")->capture_default_str();
  app.add_option("--rate-hz", rate_hz, "Samples per second")
      ->capture_default_str()
      ->check(CLI::Range(10, 5000));
  if (const auto code = conav::clients::parse_command_line(app, argc, argv, "conav-sim-haptic")) {
    return *code;
  }
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  return transport == "dds" ? conav::clients::run_dds_stylus(rate_hz, g_stop)
                            : conav::clients::run_udp_stylus(rate_hz, local, station, g_stop);
}
