// The station far from the server: the whole system with the station's gRPC link through
// conav-relay (delay, jitter, a cut), as real processes.
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/integration/process.h"
#include "tests/integration/whole_system.h"

namespace conav::testing {
namespace {

/// The station's summary at exit.
struct StationSummary {
  double chain_p50_us = -1, chain_p99_us = -1;
  double sent_per_s = -1, replies_per_s = -1;
  unsigned long long late = 0;
  double round_trip_p50_us = -1, round_trip_p99_us = -1;
  double age_p50_us = -1, age_p99_us = -1;
  int fades = 0, recoveries = 0;
};

StationSummary summary_of(const std::vector<std::string>& lines) {
  StationSummary s;
  for (const std::string& l : lines) {
    const char* c = l.c_str();
    unsigned long long sent = 0, replies = 0, held = 0;
    std::sscanf(c, "conav-station: stylus sample -> force rendered p50 %lf us, p99 %lf us",
                &s.chain_p50_us, &s.chain_p99_us);
    std::sscanf(c,
                "conav-station: commands sent %llu (%lf/s), replies %llu (%lf/s), held back at "
                "the in-flight limit %llu, late at the server %llu",
                &sent, &s.sent_per_s, &replies, &s.replies_per_s, &held, &s.late);
    std::sscanf(c, "conav-station: round trip p50 %lf us, p99 %lf us", &s.round_trip_p50_us,
                &s.round_trip_p99_us);
    std::sscanf(c, "conav-station: set-point age p50 %lf us, p99 %lf us", &s.age_p50_us,
                &s.age_p99_us);
    if (l.find("fading the force to zero") != std::string::npos) ++s.fades;
    if (l.find("fresh again") != std::string::npos) ++s.recoveries;
  }
  return s;
}

TEST(SlowLinkTest, BehindUpTo300MsEachWayTheRobotReachesTheGoalAndTheForceStaysLocal) {
  // The suite runs the ends of the range; CONAV_SLOW_LINK_ALL=1 runs the README's table (all
  // four delays).
  std::vector<double> delays_ms{0, 300};
  if (const char* all = std::getenv("CONAV_SLOW_LINK_ALL"); all && std::string(all) == "1") {
    delays_ms = {0, 50, 150, 300};
  }
  double undelayed_s = 0.0;
  std::string table =
      "one-way delay (jitter) | time to goal | min clearance | sent/s | replies/s | round trip "
      "p50/p99 | set-point age p50/p99 | stylus -> force p50/p99\n";
  for (const double d : delays_ms) {
    Wiring w;
    w.use_relay = true;
    w.relay_args = {"--delay-ms", std::to_string(d), "--jitter-ms", std::to_string(0.2 * d)};
    const WholeSystemRun run = run_whole_system(w);
    ASSERT_TRUE(run.at_goal) << d << " ms";
    EXPECT_GT(run.min_clearance_m, 0.0) << d << " ms";
    const StationSummary s = summary_of(run.station_lines);
    if (d == 0) undelayed_s = run.seconds_to_goal;
    EXPECT_LE(run.seconds_to_goal, 1.5 * undelayed_s) << d << " ms";
    // The stiffness is rendered here, on each sample: no network in that chain. A bound on
    // speed compares with this run's own link, not a number of microseconds (a busy machine
    // slows both): a chain that waited on the network would take at least the round trip.
    // Breaking it looks like: the stylus -> force p99 near the round trip (rendering on
    // replies, lock-step, as before issue 5).
    EXPECT_GE(s.chain_p99_us, 0.0);
    if (d > 0) {
      EXPECT_LT(s.chain_p99_us, 0.1 * s.round_trip_p50_us) << d << " ms";
    }
    // Pipelined: about one reply per command, whatever the round trip.
    EXPECT_GE(s.sent_per_s, 0.9 * 100) << d << " ms";
    EXPECT_GE(s.replies_per_s, 0.9 * 100) << d << " ms";
    EXPECT_EQ(s.late, 0u) << "nothing was held up in the link long enough to be late";
    EXPECT_EQ(s.fades, 0) << "below the 500 ms set-point age, the force never fades";
    if (d >= 150) {
      // The set-point is as old as the robot state behind it: one way back over the link (a
      // reply's trip), plus the state's own age at the server (up to 20 ms at the robot's
      // 50 Hz) and its time here until the next reply (up to 10 ms at 100 Hz).
      EXPECT_NEAR(1e-3 * s.age_p50_us, d + 15.0, 0.25 * d);
      EXPECT_NEAR(1e-3 * s.round_trip_p50_us, 2 * d, 0.25 * 2 * d);
    }
    char row[256];
    std::snprintf(row, sizeof(row),
                  "%.0f ms (+-%.0f) | %.1f s | %.3f m | %.1f | %.1f | %.1f/%.1f ms | %.1f/%.1f ms "
                  "| %.0f/%.0f us\n",
                  d, 0.2 * d, run.seconds_to_goal, run.min_clearance_m, s.sent_per_s,
                  s.replies_per_s, 1e-3 * s.round_trip_p50_us, 1e-3 * s.round_trip_p99_us,
                  1e-3 * s.age_p50_us, 1e-3 * s.age_p99_us, s.chain_p50_us, s.chain_p99_us);
    table += row;
  }
  std::fprintf(stderr, "%s", table.c_str());
}

TEST(SlowLinkTest, ACutStopsTheRobotAndNoCommandFromBeforeItEverDrivesIt) {
  Wiring w;
  w.use_relay = true;
  w.relay_args = {"--cut-at-s", "5", "--cut-for-s", "2"};
  w.robot_drive_log = temp_path("drive.jsonl");
  const WholeSystemRun run = run_whole_system(w);
  EXPECT_TRUE(run.at_goal) << "it went on when the link came back, on the same session";
  double cut_begin = 0, cut_end = 0;
  for (const std::string& l : run.relay_lines) {
    std::sscanf(l.c_str(), "conav-relay: cut from steady %lf s to %lf s", &cut_begin, &cut_end);
  }
  ASSERT_GT(cut_end, cut_begin) << "the relay said when it cut";
  std::ifstream log(w.robot_drive_log);
  std::optional<double> stopped_at, moving_again_at;
  int after_cut = 0;
  for (std::string line; std::getline(log, line);) {
    const auto j = nlohmann::json::parse(line);
    const double t = j["t_s"];
    const bool stale = j["pilot_stale"];
    if (t >= cut_begin && !stopped_at && stale) stopped_at = t;
    if (t >= cut_end && !stale) {
      ++after_cut;
      if (!moving_again_at) moving_again_at = t;
      EXPECT_GE(j["pilot_stamp_s"].get<double>(), cut_begin)
          << "a command sent before the cut drove the robot after it: " << line;
    }
  }
  ASSERT_TRUE(stopped_at) << "the robot was stopped during the cut";
  EXPECT_LE(*stopped_at - cut_begin, 0.3) << "within the pilot timeout and a robot period";
  ASSERT_TRUE(moving_again_at);
  EXPECT_GT(after_cut, 100) << "driven on after the link came back";
  const StationSummary s = summary_of(run.station_lines);
  EXPECT_EQ(s.fades, 1) << "the station said once that its set-point went stale";
  EXPECT_EQ(s.recoveries, 1);
  EXPECT_GT(s.late, 50u) << "the commands the cut held up were answered late, not driven";
  std::fprintf(stderr,
               "2 s cut: zero twist %.0f ms after it began; driven again %.0f ms after it "
               "ended; %llu commands late\n",
               1e3 * (*stopped_at - cut_begin), 1e3 * (*moving_again_at - cut_end), s.late);
}

}  // namespace
}  // namespace conav::testing
