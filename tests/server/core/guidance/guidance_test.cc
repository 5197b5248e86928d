#include "server/core/guidance/guidance.h"

#include <random>

#include <gtest/gtest.h>

#include "server/core/guidance/lookahead.h"
#include "server/core/planning/plan_tree.h"
#include "tests/support/allocation_counter.h"

namespace conav::guidance {
namespace {

struct World {
  geometry::Scenario scenario = geometry::builtin_scenario("default");
  std::shared_ptr<const planning::PlannedTree> tree;
  std::vector<MovingCircle> obstacles;

  World() {
    planning::silence_planner_info_logs();
    planning::PlannerParams p;
    p.max_nodes = 1500;
    tree = planning::plan_tree(scenario, p).tree;
    for (const auto& c : scenario.map.obstacles)
      obstacles.push_back({c.center, c.radius_m, {0, 0}});
  }
};

const World& world() {
  static const World w;
  return w;
}

GuidanceInput at_start(const Eigen::Vector2d& u_ref) {
  const auto& s = world().scenario.start;
  return GuidanceInput{s.position(), s.theta, u_ref};
}

TEST(GuidanceTest, ZeroCommandGivesZeroForce) {
  Guidance g(GuidanceParams{}, world().tree, world().scenario.goal);
  const GuidanceOutput out = g.step(at_start({0, 0}), world().obstacles);
  EXPECT_TRUE(out.zero_command);
  EXPECT_EQ(out.force_n, Eigen::Vector2d::Zero());
  EXPECT_EQ(out.haptic.linear_n, 0.0);
  EXPECT_EQ(out.haptic.angular_n, 0.0);
  // The guidance itself was still computed: a pilot who lets go is pulled the right way.
  EXPECT_GT(out.u_cbf_mps.norm(), 0.1);
  EXPECT_TRUE(out.raw_force_n.isApprox(GuidanceParams{}.k_f * out.u_cbf_mps));
}

TEST(GuidanceTest, ForceIsGainTimesDisagreementWithTheSafeInput) {
  GuidanceParams p;
  Guidance g(p, world().tree, world().scenario.goal);
  const Eigen::Vector2d u_ref(0.1, -0.4);
  const GuidanceOutput out = g.step(at_start(u_ref), world().obstacles);
  EXPECT_FALSE(out.zero_command);
  EXPECT_TRUE(out.force_n.isApprox(p.k_f * (out.u_cbf_mps - u_ref)));
  EXPECT_EQ(out.path_id, world().tree->start_node());
  EXPECT_LE(out.u_cbf_mps.norm(), p.cbf.max_speed_mps + 1e-9);
  // The temp goal is on the path, ahead of the robot, toward the goal.
  EXPECT_GT(out.temp_goal_m.x(), world().scenario.start.x);
  const HapticForce h = split_force(out.force_n, world().scenario.start.theta, p.k_v, p.k_omega);
  EXPECT_EQ(out.haptic.linear_n, h.linear_n);
  EXPECT_EQ(out.haptic.angular_n, h.angular_n);
}

TEST(GuidanceTest, ClfOnlyBaselineUsesTheClfInput) {
  GuidanceParams p;
  p.mode = GuidanceMode::kClfOnly;
  Guidance g(p, world().tree, world().scenario.goal);
  const Eigen::Vector2d u_ref(0.3, 0.0);
  const GuidanceOutput out = g.step(at_start(u_ref), world().obstacles);
  EXPECT_EQ(out.u_cbf_mps, out.u_clf_mps);
  EXPECT_TRUE(out.force_n.isApprox(p.k_f * (out.u_clf_mps - u_ref)));
  EXPECT_EQ(out.num_active, 0);
}

TEST(GuidanceTest, CbfDeflectsAClfInputThatRunsIntoAnObstacle) {
  GuidanceParams p;
  p.mode = GuidanceMode::kDirect;
  Guidance g(p, nullptr, world().scenario.goal);
  // Just left of obstacle 0 at (3, 5.2), r = 0.7, heading for the goal at (9, 5).
  const GuidanceInput in{{2.0, 5.15}, 0.0, {0.5, 0.0}};
  const GuidanceOutput out = g.step(in, world().obstacles);
  EXPECT_EQ(out.temp_goal_m, world().scenario.goal.position());
  EXPECT_GT(out.u_clf_mps.x(), 0.0);
  EXPECT_FALSE(out.u_cbf_mps.isApprox(out.u_clf_mps));
  ASSERT_GE(out.num_active, 1);
  EXPECT_EQ(out.active[0], 0u);  // Obstacle 0's constraint.
  EXPECT_LT(out.u_cbf_mps.x(), out.u_clf_mps.x());
}

TEST(GuidanceTest, AtTheGoalItIsDone) {
  Guidance g(GuidanceParams{}, world().tree, world().scenario.goal);
  const GuidanceInput in{world().scenario.goal.position() + Eigen::Vector2d(0.05, 0), 0, {0.4, 0}};
  const GuidanceOutput out = g.step(in, world().obstacles);
  EXPECT_TRUE(out.at_goal);
  EXPECT_EQ(out.force_n, Eigen::Vector2d::Zero());
}

TEST(GuidanceTest, NonFiniteInputIsRejectedWithZeroForce) {
  Guidance g(GuidanceParams{}, world().tree, world().scenario.goal);
  for (const GuidanceInput& in :
       {GuidanceInput{{NAN, 5}, 0, {0.3, 0}}, GuidanceInput{{1, 5}, INFINITY, {0.3, 0}},
        GuidanceInput{{1, 5}, 0, {0.3, -INFINITY}}}) {
    const GuidanceOutput out = g.step(in, world().obstacles);
    EXPECT_TRUE(out.invalid_input);
    EXPECT_EQ(out.force_n, Eigen::Vector2d::Zero());
  }
  std::vector<MovingCircle> bad = world().obstacles;
  bad[2].radius_m = NAN;
  EXPECT_TRUE(g.step(at_start({0.3, 0}), bad).invalid_input);
  // And it goes on working afterwards.
  EXPECT_FALSE(g.step(at_start({0.3, 0}), world().obstacles).invalid_input);
}

TEST(GuidanceTest, AStepAllocatesNothingWithAThousandObstacles) {
  // The map's, plus 1,000 dynamic ones (the most UpdateObstacles accepts), far enough out of
  // the way that the robot still moves, near enough to count in every QP.
  std::vector<MovingCircle> obs = world().obstacles;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> x_of(0.0, 10.0);
  for (int i = 0; i < 1000; ++i) obs.push_back({{x_of(rng), 11.0 + x_of(rng)}, 0.2, {0.2, 0}});
  Guidance g(GuidanceParams{}, world().tree, world().scenario.goal, obs.size());
  g.step(at_start({0.2, 0}), obs);  // Warm up.
  testing::start_counting_allocations();
  Eigen::Vector2d x = world().scenario.start.position();
  for (int k = 0; k < 2000; ++k) {
    // Wander, so paths switch and the QP sees different active sets.
    x += Eigen::Vector2d(0.004, 0.002 * std::sin(k * 0.01));
    g.step(GuidanceInput{x, 0.0, {0.3, 0.1}}, obs);
  }
  EXPECT_EQ(testing::stop_counting_allocations(), 0);
  // The counter itself works: a direct call of operator new (never elided) is seen, and so
  // is a guidance whose buffers were sized for fewer obstacles than it is given.
  testing::start_counting_allocations();
  void* p = ::operator new(16);
  ::operator delete(p);
  EXPECT_EQ(testing::stop_counting_allocations(), 1);
  Guidance small(GuidanceParams{}, world().tree, world().scenario.goal, 10);
  testing::start_counting_allocations();
  small.step(at_start({0.2, 0}), obs);
  EXPECT_GT(testing::stop_counting_allocations(), 0);
}

// With the look-ahead model the QP also keeps clear of where each moving obstacle will be; its
// buffers are sized for those too.
TEST(GuidanceTest, ALookaheadStepWithMovingObstaclesAllocatesNothing) {
  std::vector<MovingCircle> obs = world().obstacles;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> x_of(0.0, 10.0);
  for (int i = 0; i < 1000; ++i) obs.push_back({{x_of(rng), 11.0 + x_of(rng)}, 0.2, {0.2, 0}});
  GuidanceParams p;
  p.cbf_model = CbfModel::kLookahead;
  Guidance g(p, world().tree, world().scenario.goal, obs.size());
  g.step(at_start({0.2, 0}), obs);
  testing::start_counting_allocations();
  Eigen::Vector2d x = world().scenario.start.position();
  for (int k = 0; k < 100; ++k) {
    x += Eigen::Vector2d(0.004, 0.002 * std::sin(k * 0.01));
    g.step(GuidanceInput{x, 0.0, {0.3, 0.1}}, obs);
  }
  EXPECT_EQ(testing::stop_counting_allocations(), 0);
}

// A unicycle squeezed between an obstacle coming at it and one behind it: no velocity of its
// look-ahead point within its limits keeps both barriers. Breaking it looks like: the QP's
// answer without the limits (a turn rate the base cannot reach), or u = 0 while it closes.
TEST(GuidanceTest, PinnedTheLookaheadModelAsksForTheLeastUnsafeReachableCommand) {
  GuidanceParams p;
  p.cbf_model = CbfModel::kLookahead;
  Guidance g(p, world().tree, world().scenario.goal);
  const geometry::Pose2 s = world().scenario.start;
  const Eigen::Vector2d e = s.heading();
  const std::vector<MovingCircle> obs{{s.position() + 0.8 * e, 0.3, -0.5 * e},
                                      {s.position() - 0.8 * e, 0.3, {0, 0}}};
  const GuidanceOutput out = g.step(at_start(0.3 * e), obs);
  ASSERT_TRUE(out.qp_infeasible);
  const Twist t = lookahead_twist(out.u_cbf_mps, s.theta, p.cbf.lookahead_m);
  EXPECT_LE(std::abs(t.speed_mps), p.cbf.max_speed_mps + 1e-9);
  EXPECT_LE(std::abs(t.yaw_rate_radps), p.cbf.max_yaw_rate_radps + 1e-9);
  EXPECT_GT(out.u_cbf_mps.norm(), 0.05) << "it moves: standing still lets the obstacle in";
  EXPECT_LT(out.u_cbf_mps.dot(e), 0.0) << "away from the one closing in";
}

TEST(GuidanceTest, TheForwardTurnCuePointsAtTheSafeVelocity) {
  GuidanceParams p;
  p.turn_toward_safe_velocity = true;
  Guidance g(p, world().tree, world().scenario.goal);
  // Heading north while the guidance wants east: the cue says turn right (negative), where the
  // seed's atan of the force would say left for this force behind the robot's shoulder.
  const GuidanceInput in{world().scenario.start.position(), M_PI / 2, {0.0, 0.4}};
  const GuidanceOutput out = g.step(in, world().obstacles);
  ASSERT_GT(out.u_cbf_mps.x(), 0.0);
  EXPECT_LT(out.haptic.angular_n, 0.0);
  const double expected = p.k_omega * std::atan2(-out.u_cbf_mps.x(), out.u_cbf_mps.y());
  EXPECT_NEAR(out.haptic.angular_n, expected, 1e-12);
  EXPECT_EQ(out.haptic.linear_n, split_force(out.force_n, M_PI / 2, p.k_v, p.k_omega).linear_n);
}

TEST(GuidanceTest, RejectsBadConstruction) {
  GuidanceParams p;
  p.k_f = -1;
  EXPECT_THROW(Guidance(p, world().tree, world().scenario.goal), std::invalid_argument);
  EXPECT_THROW(Guidance(GuidanceParams{}, nullptr, world().scenario.goal), std::invalid_argument);
  EXPECT_THROW(Guidance(GuidanceParams{}, world().tree, {NAN, 0, 0}), std::invalid_argument);
  EXPECT_EQ(parse_guidance_mode("clf"), GuidanceMode::kClfOnly);
  EXPECT_THROW(parse_guidance_mode("cbf"), std::invalid_argument);
}

}  // namespace
}  // namespace conav::guidance

namespace conav::guidance {
namespace {

TEST(GuidanceTest, AtTheGoalIsJudgedOnTheMeasuredPoseNotOnAPrediction) {
  const Eigen::Vector2d goal = world().scenario.goal.position();
  const Eigen::Vector2d near_goal = goal + Eigen::Vector2d(0.05, 0);
  const Eigen::Vector2d away = goal - Eigen::Vector2d(0.8, 0);
  {
    Guidance g(GuidanceParams{}, world().tree, world().scenario.goal);
    // Predicted at the goal, but the robot is not there yet: keep guiding.
    const GuidanceOutput out = g.step({near_goal, 0.0, {0.4, 0}}, world().obstacles,
                                      geometry::Pose2{away.x(), away.y(), 0.0});
    EXPECT_FALSE(out.at_goal);
    EXPECT_NE(out.force_n, Eigen::Vector2d::Zero());
  }
  {
    Guidance g(GuidanceParams{}, world().tree, world().scenario.goal);
    // The robot is at the goal, wherever the prediction puts it.
    EXPECT_TRUE(g.step({away, 0.0, {0.4, 0}}, world().obstacles,
                       geometry::Pose2{near_goal.x(), near_goal.y(), 0.0})
                    .at_goal);
    // A non-finite measured position is refused like any non-finite input.
    EXPECT_TRUE(g.step({away, 0.0, {0.4, 0}}, world().obstacles, geometry::Pose2{NAN, 0.0, 0.0})
                    .invalid_input);
  }
}

}  // namespace
}  // namespace conav::guidance
