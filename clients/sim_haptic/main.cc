// conav-sim-haptic: a simulated haptic device as a process of its own, speaking the UDP link:
// it sends stylus samples to a station at the device's rate and renders the forces it gets.
#include <csignal>
#include <cstdio>
#include <thread>

#include <CLI/CLI.hpp>

#include "devices/sim/sim_haptic_device.h"
#include "devices/udp/udp_haptic_link.h"

namespace {
std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop = true; }
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"conav-sim-haptic: a simulated stylus on the UDP haptic link"};
  std::string station = "127.0.0.1:47000", local = "127.0.0.1:0";
  int rate_hz = 1000;
  app.add_option("--station", station, "conav-station's UDP address")->capture_default_str();
  app.add_option("--listen", local, "This device's UDP address")->capture_default_str();
  app.add_option("--rate-hz", rate_hz, "Samples per second")
      ->capture_default_str()
      ->check(CLI::Range(10, 5000));
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "conav-sim-haptic: error: %s (see --help)\n", e.what());
    return 2;
  }
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  try {
    conav::devices::SimHapticDevice stylus({});
    conav::devices::udp::Endpoint link(local, station, conav::devices::udp::Kind::kForce,
                                       50'000'000);
    std::printf("conav-sim-haptic: udp %u -> %s\n", link.local_port(), station.c_str());
    std::fflush(stdout);
    const auto period = std::chrono::microseconds(1'000'000 / rate_hz);
    auto next = std::chrono::steady_clock::now();
    while (!g_stop) {
      next += period;
      std::this_thread::sleep_until(next);
      // The force holds until a newer one arrives; a silent station means none.
      const auto f = link.latest();
      const bool fresh =
          f && std::chrono::steady_clock::now() - f->second < std::chrono::milliseconds(200);
      stylus.command_force(fresh ? f->first.payload : Eigen::Vector3d::Zero());
      stylus.step(std::chrono::duration<double>(period).count(), std::chrono::steady_clock::now());
      const auto s = stylus.latest_sample();
      link.send(conav::devices::udp::Kind::kStylus, s->position_m, s->button);
    }
    const auto c = link.counts();
    std::printf(
        "conav-sim-haptic: forces accepted %llu, malformed %llu, reordered %llu, stale %llu\n",
        static_cast<unsigned long long>(c.accepted), static_cast<unsigned long long>(c.malformed),
        static_cast<unsigned long long>(c.reordered), static_cast<unsigned long long>(c.stale));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "conav-sim-haptic: error: %s\n", e.what());
    return 2;
  }
  return 0;
}
