// conav-relay: a TCP relay with a bad link inside, for tests and for trying a set-up before
// it meets a real network: one-way delay each way, jitter (order kept), a bandwidth cap and a
// timed cut. Loopback addresses only.
#include <csignal>
#include <cstdio>
#include <thread>

#include <CLI/CLI.hpp>

#include "clients/common/command_line.h"
#include "clients/relay/link_relay.h"
#include "clients/relay/relay_options.h"

namespace {
std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop = true; }

double steady_s(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(t.time_since_epoch()).count();
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"conav-relay: forwards TCP through an impaired link (loopback only)"};
  conav::clients::RelayOptions o;
  conav::clients::add_relay_flags(app, o);
  if (const auto code = conav::clients::parse_command_line(app, argc, argv, "conav-relay")) {
    return *code;
  }
  if (const std::string why = conav::clients::relay_options_problem(o); !why.empty()) {
    std::fprintf(stderr, "conav-relay: error: %s\n", why.c_str());
    return 2;
  }
  const conav::clients::Impairment& m = o.impairment;
  const std::string& target = o.target;
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  try {
    conav::clients::LinkRelay relay(o.listen, target, m);
    // The last word is the address, as conav-server prints it, for scripts.
    std::printf("conav-relay: listening on %s\n", relay.address().c_str());
    std::printf("conav-relay: to %s, delay %.1f ms +- %.1f ms each way, %s\n", target.c_str(),
                m.delay_ms, m.jitter_ms,
                m.kbps > 0 ? (std::to_string(m.kbps) + " kbit/s").c_str() : "no bandwidth cap");
    if (m.cut_at_s >= 0.0) {
      // On the steady clock, so that a test on this machine can compare with its own stamps.
      std::printf("conav-relay: cut from steady %.6f s to %.6f s\n", steady_s(relay.cut_begin()),
                  steady_s(relay.cut_end()));
    }
    std::fflush(stdout);
    bool said_down = false, said_up = false;
    while (!g_stop) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      const auto now = std::chrono::steady_clock::now();
      if (m.cut_at_s < 0.0) continue;
      if (!said_down && now >= relay.cut_begin()) {
        std::printf("conav-relay: link down\n");
        std::fflush(stdout);
        said_down = true;
      }
      if (!said_up && now >= relay.cut_end()) {
        std::printf("conav-relay: link back\n");
        std::fflush(stdout);
        said_up = true;
      }
    }
    std::printf("conav-relay: forwarded %llu bytes up, %llu bytes down\n",
                static_cast<unsigned long long>(relay.bytes_up()),
                static_cast<unsigned long long>(relay.bytes_down()));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "conav-relay: error: %s\n", e.what());
    return 2;
  }
  return 0;
}
