#include "server/session/session.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "server/core/planning/plan_tree.h"
#include "tests/support/allocation_counter.h"

namespace conav::session {
namespace {

using Dynamic = std::vector<std::pair<std::uint32_t, guidance::MovingCircle>>;

/// A ready session on the default scenario (an 800-node tree).
struct Ready {
  ManualClock clock;
  geometry::Scenario scenario = geometry::builtin_scenario("default");
  Session::Settings settings;
  std::unique_ptr<Session> session;

  Ready() {
    planning::silence_planner_info_logs();
    settings.planner.max_nodes = 800;
    session = std::make_unique<Session>("s1-abcd", "token", "watch", "open", "default", scenario,
                                        settings, clock);
    auto outcome = std::make_shared<TreeOutcome>();
    const planning::PlanResult r = planning::plan_tree(scenario, settings.planner);
    outcome->tree = r.tree;
    outcome->solved = r.status == planning::PlanStatus::kSolved;
    session->on_tree(outcome, false);
  }
};

Dynamic far_obstacles(std::size_t n) {
  Dynamic d;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0.0, 10.0);
  for (std::size_t i = 0; i < n; ++i) {
    d.push_back({static_cast<std::uint32_t>(i), {{u(rng), 12.0 + u(rng)}, 0.2, {0.1, 0}}});
  }
  return d;
}

TEST(SessionTest, GuidanceAllocatesNothingWithAThousandDynamicObstacles) {
  Ready r;
  ASSERT_EQ(r.session->info().state, SessionState::kReady);
  r.session->set_obstacles(far_obstacles(1000));  // Grows the CBF's buffers here.
  PilotInput in;
  in.planar = true;
  in.velocity_mps = {0.3, 0.05};
  r.session->guide(in);  // Warm up.
  testing::start_counting_allocations();
  for (int k = 0; k < 500; ++k) {
    const PilotResult res = r.session->guide(in);
    ASSERT_FALSE(res.planning);
  }
  EXPECT_EQ(testing::stop_counting_allocations(), 0);
  // Set before the tree is ready, too: on_tree sizes for them.
  Ready late;
  late.session->set_obstacles(far_obstacles(1000));
  auto outcome = std::make_shared<TreeOutcome>();
  outcome->tree = planning::plan_tree(late.scenario, late.settings.planner).tree;
  outcome->solved = true;
  late.session->on_tree(outcome, false);
  late.session->guide(in);
  testing::start_counting_allocations();
  for (int k = 0; k < 100; ++k) late.session->guide(in);
  EXPECT_EQ(testing::stop_counting_allocations(), 0);
}

// Breaking it looks like: the robot driven by a command 1.4 s old, the first of a backlog a
// pilot stream delivered at once after its opening waited on a cut store link (the chaos run):
// each command of the backlog was the best delay so far, so none looked late.
TEST(SessionTest, ABacklogANewPilotStreamDeliversAtOnceDrivesNothing) {
  using namespace std::chrono_literals;
  Ready fresh;  // Made again below with a pilot_timeout_s of 0.2 s.
  fresh.settings.pilot_timeout_s = 0.2;
  fresh.session = std::make_unique<Session>("s2-abcd", "token", "watch", "open", "default",
                                            fresh.scenario, fresh.settings, fresh.clock);
  auto outcome = std::make_shared<TreeOutcome>();
  outcome->tree = planning::plan_tree(fresh.scenario, fresh.settings.planner).tree;
  outcome->solved = true;
  fresh.session->on_tree(outcome, false);
  Session& s = *fresh.session;
  const auto stamp = [&](std::chrono::milliseconds ago) {  // The station's clock: 1000 s off.
    return 1000.0 +
           std::chrono::duration<double>((fresh.clock.now() - ago).time_since_epoch()).count();
  };
  std::uint64_t events = 0;
  s.drive({{1.0, 1.0, 0.0}, 0, 0});
  ASSERT_TRUE(s.attach_pilot());
  // 1.4 s of commands, 10 ms apart, all read now.
  PilotInput in;
  in.speed_mps = 0.3;
  for (int k = 140; k >= 0; k -= 2) {
    in.seq = 140 - k;
    in.stamp_s = stamp(std::chrono::milliseconds(10 * k));
    s.guide(in);
    const DriveResult d = s.drive({{1.0, 1.0, 0.0}, 0, 0});
    EXPECT_EQ(d.speed_mps, 0.0) << "command " << in.seq << ", " << 10 * k << " ms old";
  }
  // The stream runs on, commands as they come: driven once it has run pilot_timeout_s.
  DriveResult d;
  for (int i = 0; i < 30; ++i) {
    fresh.clock.advance(10ms);
    ++in.seq;
    in.stamp_s = stamp(0ms);
    s.guide(in);
    d = s.drive({{1.0, 1.0, 0.0}, 0, 0});
    if (i < 19) {
      EXPECT_EQ(d.speed_mps, 0.0) << i;
    }
  }
  EXPECT_GT(d.speed_mps, 0.0) << "a live pilot drives";
  EXPECT_FALSE(d.pilot_stale);
  EXPECT_EQ(d.pilot_seq, in.seq);
  // The station reconnects at once: its new stream learns again, and that is no silence.
  s.snapshot(&events);  // From here on.
  s.detach_pilot();
  ASSERT_TRUE(s.attach_pilot());
  fresh.clock.advance(10ms);
  ++in.seq;
  in.stamp_s = stamp(0ms);
  s.guide(in);
  EXPECT_EQ(s.drive({{1.0, 1.0, 0.0}, 0, 0}).speed_mps, 0.0) << "learning again";
  for (const SessionEvent& e : s.snapshot(&events).events) {
    EXPECT_NE(e.kind, SessionEvent::Kind::kPilotStale) << "learning is not a silent pilot";
  }
}

TEST(SessionTest, EventsReachEachObserverOnce) {
  Ready r;
  std::uint64_t cursor = 0, other = 0;
  Snapshot s = r.session->snapshot(&cursor);
  ASSERT_EQ(s.events.size(), 2u);
  EXPECT_EQ(s.events[0].kind, SessionEvent::Kind::kPlanning);
  EXPECT_EQ(s.events[1].kind, SessionEvent::Kind::kReady);
  EXPECT_TRUE(r.session->snapshot(&cursor).events.empty());
  EXPECT_EQ(r.session->snapshot(&other).events.size(), 2u) << "another observer's own";
  EXPECT_TRUE(r.session->snapshot().events.empty()) << "no cursor, no events";
  // Far from the path (more than d_max): a new path, reported with its id.
  r.session->drive({{5.0, 1.5, 0.0}, 0, 0});
  PilotInput in;
  in.planar = true;
  in.velocity_mps = {0.2, 0};
  const PilotResult res = r.session->guide(in);
  ASSERT_TRUE(res.out.new_path);
  s = r.session->snapshot(&cursor);
  ASSERT_FALSE(s.events.empty());
  EXPECT_EQ(s.events.back().kind, SessionEvent::Kind::kNewPath);
  EXPECT_EQ(s.events.back().path_id, res.out.path_id);
  EXPECT_GT(s.events.back().stamp_s, 0.0);
}

TEST(SessionTest, RejectedCommandsAndAStalePilotAreEachOneEventPerRun) {
  Ready r;
  std::uint64_t cursor = 0;
  r.session->snapshot(&cursor);
  r.session->note_rejected();
  r.session->note_rejected();
  PilotInput in;
  in.speed_mps = 0.3;
  r.session->guide(in);  // A usable command ends the run.
  r.session->note_rejected();
  const DriveResult driven = r.session->drive({{1.0, 5.0, 0.0}, 0, 0});
  EXPECT_FALSE(driven.pilot_stale);
  r.clock.advance(std::chrono::milliseconds(300));  // Past pilot_timeout_s (0.2 s).
  EXPECT_TRUE(r.session->drive({{1.0, 5.0, 0.0}, 0, 0}).pilot_stale);
  EXPECT_TRUE(r.session->drive({{1.0, 5.0, 0.0}, 0, 0}).pilot_stale);
  std::vector<SessionEvent::Kind> kinds;
  for (const SessionEvent& e : r.session->snapshot(&cursor).events) kinds.push_back(e.kind);
  EXPECT_EQ(kinds, (std::vector<SessionEvent::Kind>{SessionEvent::Kind::kRejected,
                                                    SessionEvent::Kind::kRejected,
                                                    SessionEvent::Kind::kPilotStale}));
}

TEST(SessionTest, TheSnapshotCarriesTheStepsVectorsAndTheClearance) {
  Ready r;
  r.session->drive({{1.0, 5.0, 0.0}, 0.4, 0});
  PilotInput in;
  in.speed_mps = 0.4;
  in.predict_s = 0.05;
  const PilotResult res = r.session->guide(in);
  const Snapshot s = r.session->snapshot();
  EXPECT_EQ(s.u_cbf_mps, res.out.u_cbf_mps);
  EXPECT_EQ(s.u_clf_mps, res.out.u_clf_mps);
  EXPECT_DOUBLE_EQ(s.speed_mps, 0.4);
  EXPECT_DOUBLE_EQ(s.pilot_round_trip_s, 0.05);
  double nearest = 1e9;
  for (const geometry::Circle& c : r.scenario.map.obstacles) {
    nearest = std::min(nearest, (c.center - Eigen::Vector2d(1.0, 5.0)).norm() - c.radius_m);
  }
  EXPECT_DOUBLE_EQ(s.clearance_m, nearest);
}

TEST(SessionTest, APlanarCommandTurnsTheRobotWithTheDefaultHeadingGain) {
  Ready r;
  PilotInput in;
  in.planar = true;
  in.velocity_mps = {0.0, 0.5};  // North, the robot faces east: 90 degrees to turn.
  r.session->guide(in);
  const DriveResult d = r.session->drive({{1.0, 5.0, 0.0}, 0, 0});
  EXPECT_FALSE(d.pilot_stale);
  EXPECT_NEAR(d.yaw_rate_radps, Session::Settings{}.heading_gain_1ps * M_PI / 2, 1e-12);
  r.clock.advance(std::chrono::milliseconds(250));  // Past the 0.2 s pilot timeout.
  EXPECT_TRUE(r.session->drive({{1.0, 5.0, 0.0}, 0, 0}).pilot_stale);
}

TEST(SessionTest, TheShieldFiltersThePilotsCommandBeforeItDrivesTheRobot) {
  // The default map's obstacles; a robot 0.1 m outside the CBF ring of the first one, facing
  // it, commanded at full speed.
  const geometry::Circle o = geometry::builtin_scenario("default").map.obstacles.front();
  const double rho = std::sqrt(o.radius_m * o.radius_m + guidance::GuidanceParams{}.cbf.d_safe_m2);
  const geometry::Pose2 facing{o.center.x() - rho - 0.1, o.center.y(), 0.0};
  for (const bool on : {false, true}) {
    Ready r;
    Session::Settings s = r.settings;
    s.guidance.shield = on;
    Session shielded("s2-abcd", "token", "watch", "open", "default", r.scenario, s, r.clock);
    PilotInput in;
    in.speed_mps = 1.0;
    in.yaw_rate_radps = 0.5;
    shielded.guide(in);  // Planning: no force, but the command drives.
    const DriveResult d = shielded.drive({facing, 0, 0});
    ASSERT_FALSE(d.pilot_stale);
    EXPECT_EQ(d.shielded, on);
    if (on) {
      EXPECT_LT(d.speed_mps, 1.0);
      EXPECT_GE(d.speed_mps, 0.0);
      EXPECT_EQ(d.yaw_rate_radps, 0.5) << "the point model's shield never changes the turn";
    } else {
      EXPECT_EQ(d.speed_mps, 1.0) << "off by default: the pilot has full authority";
    }
    // Facing away it lets the command through.
    const DriveResult away = shielded.drive({{facing.x, facing.y, M_PI}, 0, 0});
    EXPECT_FALSE(away.shielded);
    EXPECT_EQ(away.speed_mps, 1.0);
  }
}

TEST(SessionTest, AnObstacleTheLaserSeesOnThePathGetsAPathRoundItAndANewPathEvent) {
  Ready r;
  Session& session = *r.session;
  std::uint64_t cursor = 0;
  session.snapshot(&cursor);  // Past "planning" and "ready".
  const std::vector<geometry::Pose2> before = session.current_path();
  const auto first_path = session.info().path_id;
  // Drive nowhere: the robot is at the start; a box 1.5 m along the path, on it.
  double along = 0.0;
  std::size_t i = 1;
  for (; i < before.size() && along < 1.5; ++i) {
    along += (before[i].position() - before[i - 1].position()).norm();
  }
  const Eigen::Vector2d box = before[i].position();
  // Moving across at 1 m/s it is the CBF's to avoid: the path stays.
  session.set_sensed_obstacles({{1, {box, 0.3, Eigen::Vector2d(0.0, 1.0)}}});
  EXPECT_EQ(session.info().path_id, first_path);
  session.set_sensed_obstacles({{1, {box, 0.3, Eigen::Vector2d::Zero()}}});
  const auto second_path = session.info().path_id;
  EXPECT_NE(second_path, first_path);
  const Snapshot snap = session.snapshot(&cursor);
  ASSERT_EQ(snap.events.size(), 1u);
  EXPECT_EQ(snap.events[0].kind, SessionEvent::Kind::kNewPath);
  EXPECT_EQ(snap.events[0].path_id, second_path);
  // The new path keeps out of the box's ring (sqrt(0.3^2 + d_safe)) over the next 3 m.
  const std::vector<geometry::Pose2> after = session.current_path();
  double ahead = 0.0;
  for (std::size_t k = 1; k < after.size() && ahead < 3.0; ++k) {
    ahead += (after[k].position() - after[k - 1].position()).norm();
    EXPECT_GE((after[k].position() - box).norm(), std::sqrt(0.09 + 0.5)) << k;
  }
  // The same scan again: nothing new.
  session.set_sensed_obstacles({{1, {box, 0.3, Eigen::Vector2d::Zero()}}});
  EXPECT_EQ(session.info().path_id, second_path);
  EXPECT_TRUE(session.snapshot(&cursor).events.empty());
}

TEST(SessionTest, SensedObstaclesAreASetOfTheirOwnThatTheCbfRespectsUntilTheyExpire) {
  Ready r;
  Session::Settings s = r.settings;
  s.guidance.shield = true;  // The shield shows what the CBF respects, on the drive command.
  Session session("s3-abcd", "token", "watch", "open", "default", r.scenario, s, r.clock);
  const geometry::Circle map_obstacle = r.scenario.map.obstacles.front();
  // Open floor in the default map, in front of a robot facing +y.
  const Eigen::Vector2d free_spot(1.0, 8.0);
  const geometry::Pose2 facing{1.0, 8.0 - 0.9, M_PI / 2};
  session.set_obstacles({{7, {{9.0, 1.0}, 0.2, Eigen::Vector2d::Zero()}}});
  const std::size_t dropped = session.set_sensed_obstacles(
      {{1, {map_obstacle.center + Eigen::Vector2d(0.05, 0.0), map_obstacle.radius_m, {0, 0}}},
       {2, {free_spot, 0.3, Eigen::Vector2d::Zero()}}});
  EXPECT_EQ(dropped, 1u) << "the laser's view of a map obstacle is the map's own";
  Snapshot snap = session.snapshot();
  ASSERT_EQ(snap.sensed.size(), 1u);
  EXPECT_EQ(snap.sensed[0].first, 2u);
  ASSERT_EQ(snap.obstacles.size(), 1u) << "a sensed update never replaces the given ones";
  PilotInput in;
  in.speed_mps = 1.0;
  session.guide(in);
  EXPECT_TRUE(session.drive({facing, 0, 0}).shielded) << "the CBF respects what was sensed";
  // A sensed update of nothing clears only the sensed set.
  session.set_sensed_obstacles({});
  snap = session.snapshot();
  EXPECT_TRUE(snap.sensed.empty());
  EXPECT_EQ(snap.obstacles.size(), 1u);
  session.guide(in);
  EXPECT_FALSE(session.drive({facing, 0, 0}).shielded);
  // And a set that is not renewed expires.
  session.set_sensed_obstacles({{3, {free_spot, 0.3, Eigen::Vector2d::Zero()}}});
  session.guide(in);
  EXPECT_TRUE(session.drive({facing, 0, 0}).shielded);
  r.clock.advance(std::chrono::milliseconds(600));  // Past the 0.5 s TTL.
  session.guide(in);
  EXPECT_FALSE(session.drive({facing, 0, 0}).shielded);
  EXPECT_TRUE(session.snapshot().sensed.empty());
  EXPECT_EQ(session.snapshot().obstacles.size(), 1u);
}

/// A robot that follows the temporary goal at 0.5 m/s for 3 s, then is set back 0.7 m along
/// its own track (0.55 m), told (`relocalizations` 1) or not (0, the control): how far the
/// temporary goal of the step after the jump is from it, and whether a kRelocalized event came.
std::pair<double, bool> set_back(bool told) {
  Ready r;
  std::vector<geometry::Pose2> track;
  geometry::Pose2 pose = r.scenario.start;
  PilotInput in;
  in.planar = true;
  for (int k = 0; k < 150; ++k) {
    r.session->drive({pose, 0.5, 0.0, 0});
    in.seq = static_cast<std::uint64_t>(k) + 1;
    const PilotResult res = r.session->guide(in);
    const Eigen::Vector2d to = res.out.temp_goal_m - pose.position();
    pose.theta = std::atan2(to.y(), to.x());
    pose.x += 0.5 * 0.02 * std::cos(pose.theta);
    pose.y += 0.5 * 0.02 * std::sin(pose.theta);
    track.push_back(pose);
    r.clock.advance(std::chrono::milliseconds(20));
  }
  // 0.55 m: past the 0.5 m of a relocalization, within d_max (0.6 m), where Algorithm 3 would
  // offer a new path anyway.
  const geometry::Pose2 back = track[track.size() - 1 - 55];  // Steps of 0.01 m.
  std::uint64_t cursor = 0;
  r.session->snapshot(&cursor);  // Past the events so far.
  r.session->drive({back, 0.5, 0.0, told ? 1U : 0U});
  in.seq = 1000;
  const PilotResult after = r.session->guide(in);
  bool event = false;
  for (const SessionEvent& e : r.session->snapshot(&cursor).events) {
    event = event || e.kind == SessionEvent::Kind::kRelocalized;
  }
  return {(after.out.temp_goal_m - back.position()).norm(), event};
}

// Breaking it looks like: the guidance keeps the progress made at the old pose, so the
// temporary goal of a robot set back stays where it was, 0.7 m further ahead than the
// look-ahead puts it (the control).
TEST(SessionRobotTest, ARelocalizedRobotTakesThePathUpFromItsNewPose) {
  const auto [control_m, control_event] = set_back(false);
  const auto [told_m, told_event] = set_back(true);
  EXPECT_FALSE(control_event);
  EXPECT_TRUE(told_event) << "watchers are told";
  EXPECT_LT(told_m, control_m - 0.3) << "the temporary goal comes back with the robot";
  std::fprintf(stderr, "temporary goal after the jump: %.3f m told, %.3f m not\n", told_m,
               control_m);
}

TEST(SessionRobotTest, ARobotThatFallsSilentIsLostAndTheForceGoesToZero) {
  Ready r;
  PilotInput in;
  in.planar = true;
  in.velocity_mps = {0.0, 0.4};  // Against the path: a force.
  EXPECT_FALSE(r.session->guide(in).robot_lost) << "no robot ever: the load generator's case";
  r.session->drive({{1.0, 5.0, 0.0}, 0, 0});
  PilotResult live = r.session->guide(in);
  EXPECT_FALSE(live.robot_lost);
  EXPECT_GT(live.out.force_n.norm(), 0.1);
  r.clock.advance(std::chrono::milliseconds(600));  // Past 0.5 s.
  const PilotResult lost = r.session->guide(in);
  EXPECT_TRUE(lost.robot_lost);
  EXPECT_EQ(lost.out.force_n, Eigen::Vector2d::Zero());
  EXPECT_EQ(lost.out.haptic.linear_n, 0.0);
  r.session->drive({{1.0, 5.0, 0.0}, 0, 0});  // Back.
  EXPECT_FALSE(r.session->guide(in).robot_lost);
}

}  // namespace
}  // namespace conav::session
