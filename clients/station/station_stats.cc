#include "clients/station/station_stats.h"

#include <cstdio>

namespace conav::clients {

void StationStats::print() {
  const std::lock_guard lock(mutex);
  std::printf("conav-station: stylus sample -> force rendered %s\n",
              latency_summary(chain_us).c_str());
  double span_s = 0.0;
  if (first_sent && last_reply) {
    span_s = std::chrono::duration<double>(*last_reply - *first_sent).count();
  }
  const double per_s = span_s > 0.0 ? 1.0 / span_s : 0.0;
  std::printf(
      "conav-station: commands sent %llu (%.1f/s), replies %llu (%.1f/s), held back at the "
      "in-flight limit %llu, late at the server %llu\n",
      static_cast<unsigned long long>(sent), per_s * static_cast<double>(sent),
      static_cast<unsigned long long>(replies), per_s * static_cast<double>(replies),
      static_cast<unsigned long long>(held_back), static_cast<unsigned long long>(late));
  std::printf("conav-station: round trip %s\n", latency_summary(round_trip_us).c_str());
  std::printf("conav-station: set-point age %s\n", latency_summary(setpoint_age_us).c_str());
}

void render_with_stats(devices::HapticDevice& device, const PilotLink& link,
                       ForceRenderer& renderer, StationStats& stats,
                       const std::atomic<bool>& stop) {
  const int max_age_ms = static_cast<int>(renderer.options().max_setpoint_age.count());
  run_force_loop(
      device, link, renderer, stop,
      [&](const ForceRenderer::Rendered& r, const devices::StylusSample& sample, bool fresh) {
        if (r.fading_changed) {
          std::printf(*r.fading_changed ? "conav-station: the guidance set-point is %.0f ms old "
                                          "(over %d ms): fading the force to zero\n"
                                        : "conav-station: the set-point is fresh again (%.0f ms "
                                          "old, limit %d ms): force back\n",
                      1e3 * r.setpoint_age_s.value_or(0.0), max_age_ms);
          std::fflush(stdout);
        }
        const Clock::time_point now = Clock::now();
        const std::lock_guard lock(stats.mutex);
        if (r.fading_changed) stats.fading = *r.fading_changed;
        stats.setpoint_age_s = r.setpoint_age_s;
        if (!fresh) return;
        stats.chain_us.add(std::chrono::duration<double, std::micro>(now - sample.stamp).count());
        if (r.setpoint_age_s) stats.setpoint_age_us.add(1e6 * *r.setpoint_age_s);
      });
}

}  // namespace conav::clients
