#include "clients/mock/mock_report.h"

#include <atomic>
#include <cstdio>
#include <iostream>
#include <mutex>
#include <thread>

#include <nlohmann/json.hpp>

#include "proto/convert/geometry_wire.h"
#include "server/report/scene_svg.h"
#include "server/report/svg_canvas.h"

namespace conav::mock {
namespace {

std::string figure(const geometry::Scenario& s, const MockResult& r) {
  report::Scene scene{s.map, 0.0, {}, {}, {}, s.start.position(), s.goal.position()};
  for (const auto& n : r.tree.nodes()) {
    auto& edge = scene.tree_edges.emplace_back();
    for (const auto& p : n.edge()) edge.push_back(convert::from_proto(p));
  }
  for (const auto& p : r.tree.path()) scene.path.push_back(convert::from_proto(p));
  for (const auto& p : r.trajectory) scene.track.push_back({p.x(), p.y(), 0.0});
  return report::scene_svg(scene);
}

}  // namespace

std::vector<MockResult> run_mock_sessions(v1::CoNav::Stub& stub, const geometry::Scenario& scenario,
                                          const MockOptions& options, std::size_t sessions,
                                          bool trace_first, bool quiet) {
  std::vector<MockResult> results(sessions);
  std::atomic<std::size_t> done{0};
  std::mutex print;
  std::vector<std::thread> threads;
  for (std::size_t i = 0; i < sessions; ++i) {
    threads.emplace_back([&, i] {
      results[i] = run_mock_session(stub, scenario, options, i == 0 && trace_first);
      const std::lock_guard lock(print);
      if (!quiet) {
        std::fprintf(stderr, "\r%zu/%zu sessions done", ++done, sessions);
        if (done == sessions) std::fputc('\n', stderr);
      }
    });
  }
  for (auto& t : threads) t.join();

  return results;
}

int report_mock(const std::vector<MockResult>& results, const geometry::Scenario& scenario,
                const std::string& svg, bool json) {
  const std::size_t sessions = results.size();
  std::size_t reached = 0, collisions = 0, failed = 0;
  double time_sum = 0.0, min_clearance = 1e300, rtt_sum = 0.0;
  nlohmann::json per = nlohmann::json::array();
  for (const MockResult& r : results) {
    reached += r.reached_goal;
    collisions += r.collided;
    failed += r.failed;
    if (r.reached_goal) time_sum += r.time_s;
    min_clearance = std::min(min_clearance, r.min_clearance_m);
    rtt_sum += r.mean_round_trip_us;
    per.push_back({{"session_id", r.session_id},
                   {"reached_goal", r.reached_goal},
                   {"collided", r.collided},
                   {"failed", r.failed},
                   {"error", r.error},
                   {"time_to_goal_s", r.time_s},
                   {"min_clearance_m", r.min_clearance_m},
                   {"path_switches", r.path_switches},
                   {"commands", r.commands},
                   {"mean_round_trip_us", r.mean_round_trip_us}});
  }
  const double mean_time = reached ? time_sum / static_cast<double>(reached) : 0.0;
  if (!svg.empty()) report::write_file(svg, figure(scenario, results[0]));
  if (json) {
    std::cout << nlohmann::json{{"sessions", sessions},
                                {"reached_goal", reached},
                                {"collisions", collisions},
                                {"failed", failed},
                                {"mean_time_to_goal_s", mean_time},
                                {"min_clearance_m", min_clearance},
                                {"mean_round_trip_us", rtt_sum / static_cast<double>(sessions)},
                                {"per_session", per}}
                     .dump()
              << '\n';
  } else {
    for (const MockResult& r : results) {
      std::printf(
          "%-14s %-9s t %6.2f s  min clearance %.3f m  %zu commands, %.0f us a round "
          "trip%s%s\n",
          r.session_id.c_str(),
          r.reached_goal ? "reached"
          : r.collided   ? "COLLIDED"
          : r.failed     ? "FAILED"
                         : "timeout",
          r.time_s, r.min_clearance_m, r.commands, r.mean_round_trip_us,
          r.error.empty() ? "" : "  ", r.error.c_str());
    }
    std::printf(
        "total: %zu/%zu reached the goal, %zu collisions, %zu failed; mean time to goal "
        "%.2f s; min clearance %.3f m\n",
        reached, sessions, collisions, failed, mean_time, min_clearance);
    if (!svg.empty()) std::printf("wrote %s\n", svg.c_str());
  }
  return reached == sessions && collisions == 0 ? 0 : 1;
}

}  // namespace conav::mock
