#include "clients/relay/relay_options.h"

#include <cstdio>

namespace conav::clients {

void add_relay_flags(CLI::App& app, RelayOptions& o) {
  Impairment& m = o.impairment;
  app.add_option("--listen", o.listen, "Where clients connect (HOST:PORT, port 0 for any)")
      ->capture_default_str();
  app.add_option("--target", o.target, "Where to forward (HOST:PORT)")->required();
  app.add_option("--delay-ms", m.delay_ms, "One-way delay, each way")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 60000.0));
  app.add_option("--jitter-ms", m.jitter_ms, "Uniform jitter on that delay (order is kept)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 60000.0));
  app.add_option("--kbps", m.kbps, "Bandwidth cap each way in kilobits/s (0: none)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1e7));
  app.add_option("--cut-at-s", m.cut_at_s, "Seconds after start when the link goes down")
      ->check(CLI::Range(0.0, 1e6));
  app.add_option("--cut-for-s", m.cut_for_s, "How long it stays down")->check(CLI::Range(0.0, 1e6));
  app.add_option("--seed", m.seed, "Seed of the jitter")->capture_default_str();
}

std::string relay_options_problem(const RelayOptions& o) {
  const Impairment& m = o.impairment;
  if (m.jitter_ms > m.delay_ms) {
    char line[128];
    std::snprintf(line, sizeof(line), "--jitter-ms %.1f is more than --delay-ms %.1f", m.jitter_ms,
                  m.delay_ms);
    return line;
  }
  if ((m.cut_at_s >= 0.0) != (m.cut_for_s > 0.0)) return "--cut-at-s and --cut-for-s go together";
  return "";
}

}  // namespace conav::clients
