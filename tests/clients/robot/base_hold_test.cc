// The robot's own fail-safes, on handed-in time: the deadman and the stale-odometry hold.
#include "clients/robot/base_hold.h"

#include <gtest/gtest.h>

namespace conav::clients {
namespace {

using namespace std::chrono_literals;

TEST(BaseHoldTest, TheLastCommandDrivesWhileFreshThenTheDeadmanStopsTheBase) {
  BaseHold hold(200ms, 200ms);
  const auto t0 = Clock::now();
  EXPECT_STREQ(hold.twist(t0, t0).why, "deadman") << "no command yet: zero";
  hold.on_command(0.4, -0.1, t0);
  const BaseHold::Twist driving = hold.twist(t0 + 150ms, t0 + 140ms);
  EXPECT_EQ(driving.speed_mps, 0.4);
  EXPECT_EQ(driving.yaw_rate_radps, -0.1);
  EXPECT_STREQ(driving.why, "server");
  const BaseHold::Twist stopped = hold.twist(t0 + 201ms, t0 + 200ms);
  EXPECT_EQ(stopped.speed_mps, 0.0);
  EXPECT_EQ(stopped.yaw_rate_radps, 0.0);
  EXPECT_STREQ(stopped.why, "deadman") << "the server fell silent";
}

// Breaking it looks like: the base driven on its last command while the odometry it was
// computed from has stopped (or only NaN samples come, which are never accepted).
TEST(BaseHoldTest, StaleOrMissingOdometryStopsTheBaseWhateverTheCommandsSay) {
  BaseHold hold(200ms, 200ms);
  const auto t0 = Clock::now();
  hold.on_command(0.4, 0.0, t0);
  EXPECT_STREQ(hold.twist(t0 + 10ms, std::nullopt).why, "odometry stale") << "none yet";
  EXPECT_STREQ(hold.twist(t0 + 10ms, t0 - 191ms).why, "odometry stale");
  EXPECT_EQ(hold.twist(t0 + 10ms, t0 - 191ms).speed_mps, 0.0);
  hold.on_command(0.4, 0.0, t0 + 100ms);  // The server still commands.
  EXPECT_EQ(hold.twist(t0 + 110ms, t0 - 100ms).speed_mps, 0.0) << "still stale: still zero";
  EXPECT_EQ(hold.twist(t0 + 110ms, t0 + 105ms).speed_mps, 0.4) << "fresh again: driven again";
  EXPECT_TRUE(hold.fresh(t0 + 110ms, t0 - 90ms));
  EXPECT_FALSE(hold.fresh(t0 + 110ms, t0 - 91ms));
}

}  // namespace
}  // namespace conav::clients
