#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "server/core/guidance/backup_check.h"
#include "server/core/guidance/cbf_filter.h"
#include "server/core/guidance/lookahead.h"
#include "server/core/guidance/setpoint_force.h"
#include "server/core/guidance/shield.h"

namespace conav::guidance {
namespace {

TEST(LookaheadTest, TheTwistOfAVelocityMovesThePointAtThatVelocity) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  for (int i = 0; i < 1000; ++i) {
    const double theta = 3.0 * u(rng), l = 0.05 + std::abs(u(rng)) / 4;
    const Eigen::Vector2d velocity(u(rng), u(rng));
    const Twist t = lookahead_twist(velocity, theta, l);
    const Eigen::Vector2d back = lookahead_velocity(t.speed_mps, t.yaw_rate_radps, theta, l);
    EXPECT_NEAR((back - velocity).norm(), 0.0, 1e-12);
    // And p' is the derivative of p along the motion (a finite difference).
    const double dt = 1e-6;
    const Eigen::Vector2d x(u(rng), u(rng));
    const Eigen::Vector2d x_next =
        x + dt * t.speed_mps * Eigen::Vector2d(std::cos(theta), std::sin(theta));
    const Eigen::Vector2d fd =
        (lookahead_point(x_next, theta + dt * t.yaw_rate_radps, l) - lookahead_point(x, theta, l)) /
        dt;
    EXPECT_NEAR((fd - velocity).norm(), 0.0, 1e-4 * (1.0 + velocity.norm()));
  }
}

TEST(LookaheadTest, ForStraightMotionItIsThePointModelShiftedByL) {
  // The look-ahead barrier of o is eq. (7) at p for a circle whose zero level is rho + l:
  // radius r' with r'^2 + d_safe = (rho + l)^2. With omega = 0 (a nominal along the heading)
  // and the speed limits out of reach, both QPs are the same problem.
  CbfParams params;
  params.q = 2.0;
  params.max_speed_mps = 5.0;  // Neither U binds: only the obstacles' rows compare.
  params.max_yaw_rate_radps = 20.0;
  params.lookahead_m = 0.3;
  CbfFilter lookahead(params), point(params);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int constrained = 0;
  for (int i = 0; i < 500; ++i) {
    const Eigen::Vector2d x(4 * u(rng), 4 * u(rng));
    const double theta = 3.0 * u(rng);
    const Eigen::Vector2d e(std::cos(theta), std::sin(theta));
    const Eigen::Vector2d p = x + params.lookahead_m * e;
    std::vector<MovingCircle> obstacles, shifted;
    for (int k = 0; k < 3; ++k) {
      MovingCircle o{
          {4 * u(rng), 4 * u(rng)}, 0.3 + 0.2 * std::abs(u(rng)), Eigen::Vector2d::Zero()};
      if (k == 0) {
        // The first just ahead, a little to one side: the nominal runs into its constraint.
        const double rho_l =
            std::sqrt(o.radius_m * o.radius_m + params.d_safe_m2) + params.lookahead_m;
        const double side = 0.5 * u(rng);
        o.center = p + (rho_l + 0.3 + 0.25 * u(rng)) *
                           Eigen::Vector2d(std::cos(theta + side), std::sin(theta + side));
      }
      if (lookahead.lookahead_barrier(p, o) < 0.0) continue;  // Start safe.
      obstacles.push_back(o);
      const double rho_l =
          std::sqrt(o.radius_m * o.radius_m + params.d_safe_m2) + params.lookahead_m;
      MovingCircle s = o;
      s.radius_m = std::sqrt(rho_l * rho_l - params.d_safe_m2);
      shifted.push_back(s);
      EXPECT_NEAR(lookahead.lookahead_barrier(p, o), point.barrier(p, s), 1e-9);
    }
    const Eigen::Vector2d nominal = 0.8 * e;  // v = 0.8, omega = 0.
    const CbfResult a = lookahead.filter_lookahead(x, theta, nominal, obstacles);
    const CbfResult b = point.filter(p, nominal, shifted);
    ASSERT_EQ(a.outcome, CbfOutcome::kSolved);
    ASSERT_EQ(b.outcome, CbfOutcome::kSolved);
    EXPECT_NEAR((a.u - b.u).norm(), 0.0, 1e-9);
    EXPECT_NEAR(a.min_barrier, b.min_barrier, 1e-9);
    constrained += a.num_active > 0 ? 1 : 0;
  }
  EXPECT_GT(constrained, 250) << "the comparison must include constrained cases";
}

/// Drives a unicycle (exact arcs, small steps) with the twist of filter_lookahead's answer
/// toward `goal` and returns the smallest h_p and centre distance over the run.
struct TrajectoryRun {
  double min_h = INFINITY;
  double min_centre_margin = INFINITY;  ///< min |x - o| - rho.
  bool moved = false;
};

TrajectoryRun drive_through(const CbfParams& params, const std::vector<MovingCircle>& obstacles,
                            geometry::Pose2 pose, const Eigen::Vector2d& goal) {
  CbfFilter cbf(params);
  TrajectoryRun run;
  const double dt = 0.002;
  const Eigen::Vector2d start = pose.position();
  for (int k = 0; k < 10000; ++k) {
    const Eigen::Vector2d p = lookahead_point(pose.position(), pose.theta, params.lookahead_m);
    const Eigen::Vector2d to_goal = goal - p;
    const Eigen::Vector2d nominal = to_goal.norm() > 1.0 ? to_goal.normalized() : to_goal;
    const CbfResult c = cbf.filter_lookahead(pose.position(), pose.theta, nominal, obstacles);
    run.min_h = std::min(run.min_h, c.min_barrier);
    for (const MovingCircle& o : obstacles) {
      const double rho = std::sqrt(o.radius_m * o.radius_m + params.d_safe_m2);
      run.min_centre_margin =
          std::min(run.min_centre_margin, (pose.position() - o.center).norm() - rho);
    }
    const Twist t = lookahead_twist(c.u, pose.theta, params.lookahead_m);
    EXPECT_LE(std::abs(t.speed_mps), params.max_speed_mps + 1e-9);
    EXPECT_LE(std::abs(t.yaw_rate_radps), params.max_yaw_rate_radps + 1e-9);
    pose = predict_pose(pose, t.speed_mps, t.yaw_rate_radps, dt);
  }
  run.moved = (pose.position() - start).norm() > 1.0;
  return run;
}

TEST(LookaheadCbfTest, TheConstraintHoldsAlongSimulatedTrajectories) {
  CbfParams params;
  params.q = 4.0;
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int runs = 0;
  for (int i = 0; i < 40; ++i) {
    // Obstacles between a start on the left and a goal on the right.
    std::vector<MovingCircle> obstacles;
    for (int k = 0; k < 4; ++k) {
      obstacles.push_back({{2.0 + 1.5 * k + 0.5 * u(rng), 0.8 * u(rng)},
                           0.3 + 0.2 * std::abs(u(rng)),
                           Eigen::Vector2d::Zero()});
    }
    const geometry::Pose2 start{0.0, 0.5 * u(rng), 0.5 * u(rng)};
    const TrajectoryRun r = drive_through(params, obstacles, start, {9.0, 0.0});
    ASSERT_TRUE(std::isfinite(r.min_h));
    // The barrier's decay bound and the fine step keep h_p at zero or above (up to the
    // integration error of one step), and with it the centre at least rho away.
    EXPECT_GT(r.min_h, -1e-3) << "trial " << i;
    EXPECT_GT(r.min_centre_margin, -1e-3) << "trial " << i;
    runs += r.moved ? 1 : 0;
  }
  EXPECT_GT(runs, 30) << "the robot must really move in most runs";
}

TEST(ShieldTest, ThePointModelBoundsTheSpeedTowardAnObstacleAndLetsTheRestThrough) {
  GuidanceParams params;
  params.cbf.q = 4.0;
  Shield shield(params);
  const std::vector<MovingCircle> wall{{{2.0, 0.0}, 0.5, Eigen::Vector2d::Zero()}};
  // Heading straight at it at full speed, 1 m from its centre (h = 0.25): slowed.
  const geometry::Pose2 at{1.0, 0.0, 0.0};
  const ShieldResult toward = shield.filter(at, 1.0, 0.3, wall);
  EXPECT_TRUE(toward.shielded);
  EXPECT_LT(toward.twist.speed_mps, 1.0);
  EXPECT_EQ(toward.twist.yaw_rate_radps, 0.3) << "the point model never changes the turn";
  const double h = 1.0 - 0.25 - params.cbf.d_safe_m2;
  EXPECT_NEAR(toward.twist.speed_mps, params.cbf.q * h / (2.0 * 1.0), 1e-12);  // 2 d v = q h.
  // Away from it, or slowly enough: unchanged.
  const ShieldResult away = shield.filter(at, -1.0, 0.0, wall);
  EXPECT_FALSE(away.shielded);
  EXPECT_EQ(away.twist.speed_mps, -1.0);
  EXPECT_FALSE(shield.filter(at, 0.1, 0.0, wall).shielded);
  // Nonsense stops the robot.
  const ShieldResult nan = shield.filter(at, NAN, 0.0, wall);
  EXPECT_TRUE(nan.shielded);
  EXPECT_EQ(nan.twist.speed_mps, 0.0);
  EXPECT_EQ(nan.twist.yaw_rate_radps, 0.0);
}

TEST(ShieldTest, TheLookaheadShieldKeepsAPilotWhoDrivesAtAnObstacleOutOfIt) {
  GuidanceParams params;
  params.cbf_model = CbfModel::kLookahead;
  params.cbf.q = 4.0;
  Shield shield(params);
  const MovingCircle o{{3.0, 0.2}, 0.5, Eigen::Vector2d::Zero()};
  const std::vector<MovingCircle> obstacles{o};
  CbfFilter probe(params.cbf);
  geometry::Pose2 pose{0.0, 0.0, 0.0};
  const double dt = 0.002;
  double min_h = INFINITY;
  int shielded = 0;
  for (int k = 0; k < 5000; ++k) {
    // The pilot: full speed, turning at the obstacle.
    const double bearing = std::atan2(o.center.y() - pose.y, o.center.x() - pose.x) - pose.theta;
    const ShieldResult s =
        shield.filter(pose, 1.0, 3.0 * std::remainder(bearing, 2 * M_PI), obstacles);
    shielded += s.shielded ? 1 : 0;
    pose = predict_pose(pose, s.twist.speed_mps, s.twist.yaw_rate_radps, dt);
    min_h = std::min(min_h,
                     probe.lookahead_barrier(
                         lookahead_point(pose.position(), pose.theta, params.cbf.lookahead_m), o));
  }
  EXPECT_GT(shielded, 100);
  EXPECT_GT(min_h, -1e-3);
  EXPECT_GT((pose.position() - o.center).norm(), std::sqrt(0.25 + params.cbf.d_safe_m2) - 1e-3);
}

TEST(ShieldTest, SqueezedBetweenTwoObstaclesItDrivesAtSpeedIntoNeither) {
  // The robot at the origin facing +x, inside both rings: one obstacle 0.9 m ahead, one 0.8 m
  // behind. Nothing within the limits keeps both barriers; the least violation is not to
  // drive at speed into either.
  GuidanceParams params;
  params.cbf_model = CbfModel::kLookahead;
  Shield shield(params);
  const std::vector<MovingCircle> squeeze{{{0.9, 0.0}, 0.4, Eigen::Vector2d::Zero()},
                                          {{-0.8, 0.0}, 0.4, Eigen::Vector2d::Zero()}};
  const ShieldResult s = shield.filter({0.0, 0.0, 0.0}, 1.0, 0.0, squeeze);
  EXPECT_TRUE(s.shielded);
  EXPECT_LT(std::abs(s.twist.speed_mps), 0.15) << "neither forward nor back at speed";
  // The same command with the rear obstacle gone: back away from the front one.
  const ShieldResult one = shield.filter({0.0, 0.0, 0.0}, 1.0, 0.0, {squeeze.begin(), 1});
  EXPECT_LT(one.twist.speed_mps, -0.05);
}

TEST(ShieldTest, AMovingObstacleAlsoStandsWhereItWillBe) {
  // An obstacle 1.8 m ahead coming at 1 m/s: at rest it leaves the pilot's 0.3 m/s alone; in
  // a second it will be 0.8 m ahead, the robot inside its ring.
  GuidanceParams params;
  params.cbf_model = CbfModel::kLookahead;
  params.cbf.braking_decel_mps2 = 0.0;  // The prediction alone.
  Shield shield(params);
  const MovingCircle still{{1.8, 0.0}, 0.4, Eigen::Vector2d::Zero()};
  MovingCircle coming = still;
  coming.velocity_mps = {-1.0, 0.0};
  EXPECT_FALSE(shield.filter({0.0, 0.0, 0.0}, 0.3, 0.0, {&still, 1}).shielded);
  const ShieldResult s = shield.filter({0.0, 0.0, 0.0}, 0.3, 0.0, {&coming, 1});
  EXPECT_TRUE(s.shielded);
  EXPECT_LT(s.twist.speed_mps, 0.3);
}

TEST(BackupCheckTest, AWayOutDependsOnHowFastTheBaseCanChangeItsSpeed) {
  // At 1 m/s straight at a 0.3 m obstacle 1.9 m ahead (its ring: 0.768 m). Holding full speed
  // 0.1 s and then braking at 1 m/s^2 stops 0.6 m on: just clear. At 0.3 m/s^2 it cannot.
  const std::vector<MovingCircle> ahead{{{1.9, 0.0}, 0.3, Eigen::Vector2d::Zero()}};
  const geometry::Pose2 pose{0.0, 0.0, 0.0};
  const Twist now{1.0, 0.0}, full{1.0, 0.0};
  BackupParams p;
  const double quick = backup_margin(pose, now, full, ahead, p);
  p.accel_mps2 = 0.3;
  p.yaw_accel_radps2 = 0.3;
  const double slow = backup_margin(pose, now, full, ahead, p);
  EXPECT_GT(quick, 0.0);
  EXPECT_LT(slow, 0.0);
  // Far away, every command leaves plenty.
  const std::vector<MovingCircle> far{{{9.0, 0.0}, 0.3, Eigen::Vector2d::Zero()}};
  EXPECT_GT(backup_margin(pose, now, full, far, p), 2.0);
  // Standing still with an obstacle coming from behind at 0.5 m/s: driving on (ahead, away
  // from it) is the way out; the margin counts where it will be, not where it is.
  const std::vector<MovingCircle> behind{{{-1.2, 0.0}, 0.3, Eigen::Vector2d(0.5, 0.0)}};
  BackupParams q;
  const double go = backup_margin(pose, {0, 0}, {1.0, 0.0}, behind, q);
  const double stay_at_rest = std::hypot(1.2, 0.0) - std::sqrt(0.09 + 0.5);
  EXPECT_GT(go, 0.0);
  EXPECT_LT(go, stay_at_rest) << "it comes nearer before the robot is up to speed";
}

TEST(SetpointForceTest, TheLookaheadModelTakesURefAtThePointAndSplitsTheForceOnTheAxes) {
  ForceSetpoint sp;
  sp.heading_rad = M_PI / 2;  // Facing +y.
  sp.lookahead_m = 0.25;
  sp.u_target_mps = {0.0, 1.0};
  // (v, omega) = (1, 2): p moves at R(theta) [1, 0.5] = (-0.5, 1).
  const Eigen::Vector2d u_ref = command_velocity(sp, 1.0, 2.0);
  EXPECT_NEAR(u_ref.x(), -0.5, 1e-12);
  EXPECT_NEAR(u_ref.y(), 1.0, 1e-12);
  const SetpointForce f = force_at(sp, u_ref);
  // F = k_f (u_target - u_ref) = 10 (0.5, 0): along -lateral (right of the heading).
  EXPECT_NEAR(f.force_n.x(), 5.0, 1e-12);
  EXPECT_NEAR(f.haptic.linear_n, 0.0, 1e-12);
  EXPECT_NEAR(f.haptic.angular_n, -5.0, 1e-12) << "turn right, as a spring on the turn axis";
  sp.lookahead_m = 0.0;  // The point model ignores omega.
  EXPECT_NEAR((command_velocity(sp, 1.0, 2.0) - Eigen::Vector2d(0.0, 1.0)).norm(), 0.0, 1e-12);
}

}  // namespace
}  // namespace conav::guidance
