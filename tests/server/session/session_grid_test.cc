// A session on an occupancy-grid map: the grid's cells near the robot reach the CBF and the
// shield, without an allocation per step.
#include <cmath>

#include <gtest/gtest.h>

#include "server/core/geometry/distance_field.h"
#include "server/core/planning/plan_tree.h"
#include "server/session/session.h"
#include "tests/support/allocation_counter.h"

namespace conav::session {
namespace {

using namespace std::chrono_literals;

/// A 10 m room as a 0.05 m grid, a wall across it at x = 4.9-5.1 m with a 0.9 m door at
/// y = 6.0-6.9 m.
std::shared_ptr<const geometry::DistanceField> walled_room() {
  geometry::OccupancyGrid g;
  g.width = g.height = 200;
  g.resolution_m = 0.05;
  g.cells.assign(std::size_t{200} * 200, 0);
  for (std::uint32_t y = 0; y < 200; ++y) {
    if (y >= 120 && y < 138) continue;
    for (std::uint32_t x = 98; x < 102; ++x) {
      g.cells[g.index(x, y)] = geometry::OccupancyGrid::kOccupied;
    }
  }
  return std::make_shared<geometry::DistanceField>(g);
}

/// From p to the wall's nearer half (0 inside it).
double wall_gap(const Eigen::Vector2d& p) {
  const double dx = std::max({4.9 - p.x(), 0.0, p.x() - 5.1});
  const double dy = std::max(p.y() - 6.0, 0.0);
  return std::hypot(dx, dy);
}

struct GridSession {
  ManualClock clock;
  geometry::Scenario scenario;
  Session::Settings settings;
  std::unique_ptr<Session> session;

  explicit GridSession(bool with_grid_in_session) {
    planning::silence_planner_info_logs();
    scenario.name = "walled";
    scenario.map.bounds = {0.0, 0.0, 10.0, 10.0};
    scenario.map.grid = walled_room();
    scenario.start = {1.0, 3.0, 0.0};
    scenario.goal = {9.0, 3.0, 0.0};
    settings.planner.max_nodes = 1500;
    settings.guidance.shield = true;
    auto outcome = std::make_shared<TreeOutcome>();
    const planning::PlanResult r = planning::plan_tree(scenario, settings.planner);
    outcome->tree = r.tree;
    outcome->solved = r.status == planning::PlanStatus::kSolved;
    geometry::Scenario own = scenario;
    if (!with_grid_in_session) own.map.grid = nullptr;  // The control: a session blind to it.
    session = std::make_unique<Session>("s1-grid", "token", "watch", "open", "walled", own,
                                        settings, clock);
    session->on_tree(outcome, false);
  }

  /// A pilot who pushes straight at the wall (+x, 0.5 m/s) from (4.0, 3.0) for 4 s, the
  /// robot (a unicycle) driving what the session tells it; the least gap to the wall.
  double push_at_the_wall() {
    geometry::Pose2 pose{4.0, 3.0, 0.0};
    double least = 1e9;
    constexpr double dt = 0.01;
    for (int k = 0; k < 400; ++k) {
      PilotInput in;
      in.seq = static_cast<std::uint64_t>(k) + 1;
      in.planar = true;
      in.velocity_mps = {0.5, 0.0};
      session->guide(in);
      const DriveResult d = session->drive({pose, 0.0, 0.0});
      pose.x += d.speed_mps * std::cos(pose.theta) * dt;
      pose.y += d.speed_mps * std::sin(pose.theta) * dt;
      pose.theta += d.yaw_rate_radps * dt;
      least = std::min(least, wall_gap(pose.position()));
      clock.advance(10ms);
    }
    return least;
  }
};

// Breaking it looks like: the shield (and the CBF) blind to the grid, so the pilot drives the
// robot's centre into the wall, as the control does.
TEST(SessionGridTest, TheShieldKeepsARobotPushedAtAGridWallOffIt) {
  GridSession blind(false);
  ASSERT_EQ(blind.session->info().state, SessionState::kReady);
  EXPECT_LE(blind.push_at_the_wall(), 0.0) << "without the grid the pilot reaches the wall";
  GridSession sees(true);
  const double gap = sees.push_at_the_wall();
  EXPECT_GT(gap, 0.05) << "the shield stops it short of the wall";
  // The snapshot's clearance counts the grid: the robot's centre to the wall, less at most a
  // cell's diagonal.
  const double c = sees.session->snapshot().clearance_m;
  EXPECT_LE(c, gap + 0.2);
  EXPECT_GT(c, 0.0);
}

// Breaking it looks like: the laser's view of a door jamb kept as a sensed obstacle, which the
// CBF then counts twice and the reroute takes for something new in the doorway.
TEST(SessionGridTest, WhatTheLaserSeesOfTheGridsWallsIsTheMapsOwn) {
  GridSession s(true);
  const std::size_t dropped = s.session->set_sensed_obstacles(
      {{1, {{5.0, 5.9}, 0.15, Eigen::Vector2d::Zero()}},    // In the wall, by the door.
       {2, {{5.2, 7.0}, 0.10, Eigen::Vector2d::Zero()}},    // Just past the jamb's corner.
       {3, {{3.0, 3.0}, 0.30, Eigen::Vector2d::Zero()}}});  // On the open floor.
  EXPECT_EQ(dropped, 2u);
  const Snapshot snap = s.session->snapshot();
  ASSERT_EQ(snap.sensed.size(), 1u);
  EXPECT_EQ(snap.sensed[0].first, 3u);
}

TEST(SessionGridTest, GuidanceOnAGridAllocatesNothing) {
  GridSession s(true);
  PilotInput in;
  in.planar = true;
  in.velocity_mps = {0.3, 0.05};
  s.session->drive({{4.3, 5.5, 0.0}, 0.0, 0.0});  // Near the wall and the door: cells in range.
  s.session->guide(in);
  testing::start_counting_allocations();
  for (int k = 0; k < 500; ++k) {
    s.session->guide(in);
    s.session->drive({{4.3, 5.5, 0.0}, 0.0, 0.0});
  }
  EXPECT_EQ(testing::stop_counting_allocations(), 0);
}

}  // namespace
}  // namespace conav::session
