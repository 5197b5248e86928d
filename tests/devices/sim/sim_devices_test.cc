#include <cmath>

#include <gtest/gtest.h>

#include "devices/sim/sim_haptic_device.h"
#include "devices/sim/sim_robot_base.h"

namespace conav::devices {
namespace {

TEST(SimRobotBaseTest, IntegratesAUnicycleWithinItsLimits) {
  SimRobotBase base({0, 0, 0}, {1.0, 2.0});
  const auto t = std::chrono::steady_clock::now();
  base.command_twist(0.5, 0.0);
  for (int i = 0; i < 100; ++i) base.step(0.01, t);
  EXPECT_NEAR(base.latest_odometry()->pose.x, 0.5, 1e-9);
  base.command_twist(5.0, 9.0);  // Clamped.
  EXPECT_EQ(base.commanded(), (std::pair<double, double>{1.0, 2.0}));
  // A quarter turn at radius 0.5: v = 1, omega = 2, for pi/4 s.
  SimRobotBase turn({0, 0, 0}, {1.0, 2.0});
  turn.command_twist(1.0, 2.0);
  for (int i = 0; i < 785; ++i) turn.step(0.001, t);
  const geometry::Pose2 p = turn.latest_odometry()->pose;
  EXPECT_NEAR(p.x, 0.5, 2e-3);
  EXPECT_NEAR(p.y, 0.5, 2e-3);
  EXPECT_NEAR(p.theta, M_PI / 2, 3e-3);
  turn.command_twist(NAN, 1.0);
  EXPECT_EQ(turn.commanded().first, 0.0);
}

TEST(SimHapticDeviceTest, TheStylusYieldsToTheForceAndReturnsWhenReleased) {
  SimHapticDevice d({0.01, 0.02, 0.5, 0.08, 0.03});
  const auto t = std::chrono::steady_clock::now();
  EXPECT_NEAR(d.latest_sample()->position_m.x(), 0.03, 1e-12);  // Engaged forward.
  d.command_force({-1.0, 2.0, 0.0});
  d.step(0.5, t);
  EXPECT_NEAR(d.latest_sample()->position_m.x(), 0.03 - 0.005, 1e-12);
  EXPECT_NEAR(d.latest_sample()->position_m.y(), 0.02, 1e-12);
  // Held sideways, the lateral axis settles where the push balances the hand's relaxation.
  for (int i = 0; i < 2000; ++i) d.step(0.005, t);
  EXPECT_NEAR(d.latest_sample()->position_m.y(), 0.02 * 2.0 * 0.5, 1e-6);
  d.command_force({0.0, 1000.0, 0.0});
  d.step(10.0, t);
  EXPECT_NEAR(d.latest_sample()->position_m.y(), 0.08, 1e-12);  // The workspace's edge.
  d.release();
  d.step(0.01, t);
  EXPECT_EQ(d.latest_sample()->position_m, Eigen::Vector3d::Zero());
}

TEST(SimHapticDeviceTest, AHandBrakedToAStopPushesOnAgainWhenNoForceComes) {
  SimHapticDevice::Params p;  // reengage_s = 1 s, engage_m = 3 cm.
  SimHapticDevice d(p);
  const auto t = std::chrono::steady_clock::now();
  d.command_force({-30.0, 0.0, 0.0});  // The CBF brakes: the hand yields back past centre.
  for (int i = 0; i < 100; ++i) d.step(0.001, t);
  EXPECT_LT(d.latest_sample()->position_m.x(), 0.0);
  d.command_force(Eigen::Vector3d::Zero());  // Stopped: the guidance renders nothing.
  for (int i = 0; i < 3000; ++i) d.step(0.001, t);
  EXPECT_NEAR(d.latest_sample()->position_m.x(), p.engage_m, 0.003) << "pushed on, e^-3 left";
  // The study's hand does not.
  p.reengage_s = 0.0;
  SimHapticDevice patient(p);
  patient.command_force({-30.0, 0.0, 0.0});
  for (int i = 0; i < 100; ++i) patient.step(0.001, t);
  const double stopped = patient.latest_sample()->position_m.x();
  patient.command_force(Eigen::Vector3d::Zero());
  for (int i = 0; i < 3000; ++i) patient.step(0.001, t);
  EXPECT_EQ(patient.latest_sample()->position_m.x(), stopped);
}

}  // namespace
}  // namespace conav::devices
