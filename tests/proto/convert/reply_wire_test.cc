#include "proto/convert/reply_wire.h"

#include <cmath>

#include <gtest/gtest.h>

namespace conav::convert {
namespace {

guidance::ForceSetpoint example() {
  guidance::ForceSetpoint sp;
  sp.heading_rad = 0.5;
  sp.k_f = 12.0;
  sp.k_v = 0.8;
  sp.k_omega = 1.5;
  sp.zero_command_mps = 1e-3;
  sp.max_force_n = 2.0;
  sp.turn_toward_safe_velocity = true;
  sp.lookahead_m = 0.1;
  return sp;
}

TEST(ReplyWireTest, TheSetpointGoesOutAndComesBackAsItWas) {
  v1::GuidanceReply reply;
  fill(example(), &reply);
  *reply.mutable_u_cbf_mps() = [] {
    v1::Vector2 v;
    v.set_x(0.3);
    v.set_y(-0.1);
    return v;
  }();
  const guidance::ForceSetpoint back = setpoint(reply);
  EXPECT_FALSE(back.no_force);
  EXPECT_EQ(back.heading_rad, 0.5);
  EXPECT_EQ(back.k_f, 12.0);
  EXPECT_EQ(back.k_v, 0.8);
  EXPECT_EQ(back.k_omega, 1.5);
  EXPECT_EQ(back.zero_command_mps, 1e-3);
  EXPECT_EQ(back.max_force_n, 2.0) << "the server's bound reaches the station";
  EXPECT_TRUE(back.turn_toward_safe_velocity);
  EXPECT_EQ(back.lookahead_m, 0.1);
  EXPECT_EQ(back.u_target_mps, Eigen::Vector2d(0.3, -0.1));
}

TEST(ReplyWireTest, AReplyThatCannotBeRenderedSafelyRendersNothing) {
  for (const double bad_bound : {0.0, -1.0, double{NAN}, double{INFINITY}}) {
    guidance::ForceSetpoint sp = example();
    sp.max_force_n = bad_bound;
    v1::GuidanceReply reply;
    fill(sp, &reply);
    EXPECT_TRUE(setpoint(reply).no_force) << bad_bound;
  }
  v1::GuidanceReply nan_gain;
  fill(example(), &nan_gain);
  nan_gain.set_k_f(NAN);
  EXPECT_TRUE(setpoint(nan_gain).no_force);
  v1::GuidanceReply at_goal;
  fill(example(), &at_goal);
  at_goal.set_at_goal(true);
  EXPECT_TRUE(setpoint(at_goal).no_force);
}

}  // namespace
}  // namespace conav::convert
