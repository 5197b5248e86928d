#include "clients/common/client_logic.h"
#include "clients/common/percentiles.h"
#include "clients/common/sensed_obstacles.h"
#include "server/core/sensing/scan_simulator.h"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

namespace conav::clients {
namespace {

using namespace std::chrono_literals;

TEST(StylusMappingTest, ForwardIsSpeedLeftIsYawRateWithADeadband) {
  const StylusMapping m;
  const auto ahead = m.to_command({0.024, 0.0, 0.0});
  EXPECT_NEAR(ahead.speed_mps, 12.0 * 0.020, 1e-12);
  EXPECT_EQ(ahead.yaw_rate_radps, 0.0);
  const auto left = m.to_command({0.0, 0.014, 0.0});
  EXPECT_NEAR(left.yaw_rate_radps, 30.0 * 0.010, 1e-12);
  const auto back_right = m.to_command({-0.05, -0.05, 0.0});
  EXPECT_LT(back_right.speed_mps, 0.0);
  EXPECT_LT(back_right.yaw_rate_radps, 0.0);
  EXPECT_GE(back_right.speed_mps, -m.max_speed_mps);
  EXPECT_GE(back_right.yaw_rate_radps, -m.max_yaw_rate_radps);
  // Released to its centre (within the deadband): u_ref = 0.
  const auto centred = m.to_command({0.003, -0.002, 0.01});
  EXPECT_EQ(centred.speed_mps, 0.0);
  EXPECT_EQ(centred.yaw_rate_radps, 0.0);
  const auto nan = m.to_command({NAN, 0.0, 0.0});
  EXPECT_EQ(nan.speed_mps, 0.0);
}

TEST(StylusMappingTest, ForceGoesBackOntoTheSameAxesClamped) {
  const StylusMapping m;
  const Eigen::Vector3d f = m.to_stylus_force(1.0, -0.5, 25.0);
  EXPECT_DOUBLE_EQ(f.x(), 1.0);
  EXPECT_DOUBLE_EQ(f.y(), -0.5);
  EXPECT_NEAR(m.to_stylus_force(30.0, 40.0, 25.0).norm(), m.max_device_force_n, 1e-12);
  EXPECT_EQ(m.to_stylus_force(INFINITY, 0.0, 25.0), Eigen::Vector3d::Zero());
  EXPECT_EQ(m.to_stylus_force(0.0, NAN, 25.0), Eigen::Vector3d::Zero());
  EXPECT_EQ(m.to_stylus_force(1.0, 1.0, NAN), Eigen::Vector3d::Zero());
  // The server's bound first, then the gain, then the device's: a big gain cannot carry an
  // out-of-range force through, and a huge one that overflows renders nothing.
  StylusMapping strong;
  strong.force_gain = 0.1;
  strong.max_device_force_n = 100.0;
  EXPECT_NEAR(strong.to_stylus_force(1e6, 0.0, 25.0).x(), 0.1 * 25.0, 1e-12);
  EXPECT_NEAR(strong.to_stylus_force(0.0, -1e6, 2.0).y(), -0.1 * 2.0, 1e-12);
  strong.force_gain = 1e308;
  EXPECT_EQ(strong.to_stylus_force(1e6, 1e6, 25.0), Eigen::Vector3d::Zero());
}

TEST(ForceScaleTest, FullWhileFreshThenARampToZero) {
  const auto t0 = Clock::now();
  EXPECT_EQ(force_scale(std::nullopt, t0, 50ms, 100ms), 0.0);
  EXPECT_EQ(force_scale(t0, t0 + 40ms, 50ms, 100ms), 1.0);
  EXPECT_NEAR(force_scale(t0, t0 + 100ms, 50ms, 100ms), 0.5, 1e-9);
  EXPECT_EQ(force_scale(t0, t0 + 151ms, 50ms, 100ms), 0.0);
}

TEST(DeadmanTest, TheLastCommandHoldsUntilTheTimeout) {
  Deadman d(200ms);
  const auto t0 = Clock::now();
  EXPECT_TRUE(d.current(t0).expired);
  d.on_command(0.5, 0.1, t0);
  EXPECT_FALSE(d.current(t0 + 150ms).expired);
  EXPECT_EQ(d.current(t0 + 150ms).speed_mps, 0.5);
  const auto late = d.current(t0 + 201ms);
  EXPECT_TRUE(late.expired);
  EXPECT_EQ(late.speed_mps, 0.0);
  EXPECT_EQ(late.yaw_rate_radps, 0.0);
}

TEST(OdomToMapTest, AppliesTheOriginPose) {
  const geometry::Pose2 origin{1.0, 5.0, std::numbers::pi / 2};
  const geometry::Pose2 p = odom_to_map(origin, {2.0, 0.0, 0.1});
  EXPECT_NEAR(p.x, 1.0, 1e-12);
  EXPECT_NEAR(p.y, 7.0, 1e-12);
  EXPECT_NEAR(p.theta, std::numbers::pi / 2 + 0.1, 1e-12);
  EXPECT_EQ(odom_to_map(origin, {0, 0, 0}), origin);
}

}  // namespace
}  // namespace conav::clients

namespace conav::clients {
namespace {

TEST(SampleReservoirTest, KeepsAFixedNumberAndThePercentilesOfTheWholeRun) {
  SampleReservoir r(10'000);
  // A run whose second half is slower: a last-N buffer would report only the slow half.
  for (int i = 0; i < 1'000'000; ++i) r.add(i < 500'000 ? 100.0 + i % 100 : 1000.0 + i % 100);
  EXPECT_EQ(r.seen(), 1'000'000u);
  EXPECT_EQ(r.kept().size(), 10'000u);
  const Percentiles p = percentiles(r.kept());
  EXPECT_GE(p.p50, 150.0 - 1e-9) << "the median sits between the halves";
  EXPECT_LE(p.p50, 1000.0 + 1e-9);
  EXPECT_GT(p.p99, 1000.0);
  EXPECT_NE(latency_summary(r).find("(1000000 samples)"), std::string::npos);
  SampleReservoir few(10);
  for (int i = 0; i < 5; ++i) few.add(i);
  EXPECT_EQ(few.kept().size(), 5u) << "below capacity everything is kept";
  EXPECT_EQ(latency_summary(SampleReservoir{}), "no samples");
}

TEST(SensedObstaclesTest, AScanBecomesTrackedCirclesInTheMapFrame) {
  // A laser 0.1 m ahead of the base's centre, the robot at (1, 2) facing +y.
  SensedObstacles sensed({0.1, 0.0, 0.0});
  const geometry::Pose2 robot{1.0, 2.0, 1.5707963267948966};
  const geometry::Bounds room{-5, -5, 10, 10};
  std::mt19937_64 rng(3);
  const geometry::Pose2 laser = geometry::compose(robot, {0.1, 0.0, 0.0});
  EXPECT_NEAR(laser.y, 2.1, 1e-12);
  const std::vector<geometry::Circle> at_0{{Eigen::Vector2d(1.0, 4.0), 0.3}};
  const v1::UpdateObstaclesRequest a =
      sensed.update(sensing::simulate_scan(at_0, room, laser, {}, rng), robot, 10.0);
  EXPECT_TRUE(a.sensed());
  ASSERT_EQ(a.obstacles_size(), 1);
  EXPECT_NEAR(a.obstacles(0).circle().x_m(), 1.0, 0.05);
  EXPECT_NEAR(a.obstacles(0).circle().y_m(), 4.0, 0.05);
  // 0.1 s later it is 5 cm to the right: the same track, moving about 0.5 m/s along +x.
  const std::vector<geometry::Circle> at_1{{Eigen::Vector2d(1.05, 4.0), 0.3}};
  const v1::UpdateObstaclesRequest b =
      sensed.update(sensing::simulate_scan(at_1, room, laser, {}, rng), robot, 10.1);
  ASSERT_EQ(b.obstacles_size(), 1);
  EXPECT_EQ(b.obstacles(0).id(), a.obstacles(0).id());
  EXPECT_GT(b.obstacles(0).velocity_mps().x(), 0.1);
  EXPECT_THROW(SensedObstacles({0, 0, 0}, sensing::ScanCircleParams{.min_points = 0}),
               std::invalid_argument);
}

}  // namespace
}  // namespace conav::clients
