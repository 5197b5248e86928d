#pragma once

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "server/mcap/mcap_reader.h"
#include "server/report/scene_svg.h"
#include "server/report/time_plot_svg.h"

namespace conav::mcap {

/// Percentiles of a sample (NaN-free), for the summary.
struct Spread {
  std::size_t n = 0;
  double mean = 0, p50 = 0, p95 = 0, p99 = 0, max = 0;
};

/// What conav-ctl replay says about a recording (README, "Recordings").
struct ReplaySummary {
  std::string session_id;
  std::string profile = "conav";  ///< The recording's: conav or ros2.
  bool complete = false;          ///< The recorder closed the file (a summary section is there).
  double duration_s = 0;          ///< First to last message.
  /// From the first pilot command to the first reply at the goal; none if it never got there.
  std::optional<double> time_to_goal_s;
  /// The robot's centre to the nearest obstacle's edge (map, given and sensed), over every
  /// robot state; infinite without states.
  double min_clearance_m = 0;
  /// "new path" events (Algorithm 3's and reroutes); in a ros2 recording, which has no
  /// events, the path's changes.
  std::size_t new_paths = 0;
  std::size_t rejected = 0, qp_infeasible = 0, force_limited = 0;  ///< Guidance replies so.
  Spread force_n;                                                  ///< |F| of every guidance reply.
  Spread round_trip_ms;  ///< The station's round trip, as its commands said (predict_s).
  Spread compute_us;     ///< Server time per pilot command.
  std::map<std::string, std::size_t> messages;  ///< By topic.

  nlohmann::json to_json() const;
};

/// A recording decoded: its summary, its scene (like the seed's Fig. 5: map, safety rings,
/// tree, the last suggested path, the robot's track, start and goal) and its time series.
struct Replay {
  ReplaySummary summary;
  report::Scene scene;
  std::vector<report::TimeSeries> plots;  ///< |F|, speed, clearance, round trip.
};

/// Either profile (ros2_reading.h says what a ros2 recording gives back); `messages` counts
/// the file's own topics.
/// @throws std::runtime_error for a file that is not a conav recording (no schemas it knows,
///   a message that does not decode).
Replay replay(const McapFile& file);

}  // namespace conav::mcap
