#include "clients/common/pilot_link.h"

#include <gtest/gtest.h>

namespace conav::clients {
namespace {

v1::GuidanceReply reply(std::uint64_t seq, double server_s, double robot_age_s = 0.0) {
  v1::GuidanceReply r;
  r.set_seq(seq);
  r.set_server_stamp_s(server_s);
  r.set_robot_state_age_s(robot_age_s);
  r.set_k_f(10.0);
  r.set_k_v(1.0);
  r.set_k_omega(1.0);
  r.set_max_force_n(25.0);
  r.mutable_u_cbf_mps()->set_x(0.5);
  return r;
}

TEST(ClockOffsetTest, TheFastestRoundTripGivesTheOffset) {
  ClockOffset c;
  EXPECT_FALSE(c.offset_s());
  // Server clock = ours + 100 s; 50 ms each way, then a queued one that is slower back.
  c.add(1.000, 101.050, 1.100);
  EXPECT_NEAR(*c.offset_s(), 100.0, 1e-9);
  c.add(2.000, 102.050, 2.400);  // 350 ms back: asymmetric, but slower, so not used.
  EXPECT_NEAR(*c.offset_s(), 100.0, 1e-9);
}

TEST(PilotLinkTest, RepliesMatchTheirCommandsAndTheInFlightLimitHoldsBack) {
  PilotLink link(3);
  for (std::uint64_t i = 1; i <= 3; ++i) {
    ASSERT_TRUE(link.may_send());
    link.on_sent(i, 10.0 + 0.01 * static_cast<double>(i));
  }
  EXPECT_FALSE(link.may_send()) << "three unanswered: the next tick is skipped";
  const auto rt = link.on_reply(reply(2, 10.07), 10.12);  // 1 was skipped: forgotten.
  ASSERT_TRUE(rt);
  EXPECT_NEAR(*rt, 0.10, 1e-9);
  EXPECT_EQ(link.in_flight(), 1u);
  EXPECT_TRUE(link.may_send());
  EXPECT_FALSE(link.on_reply(reply(2, 10.08), 10.13)) << "no command 2 in flight any more";
  link.new_stream();
  EXPECT_EQ(link.in_flight(), 0u);
  EXPECT_FALSE(link.on_reply(reply(3, 10.09), 10.14)) << "the old stream's never come";
}

TEST(PilotLinkTest, TheSetpointIsBornWhenTheRobotStateBehindItWasMeasured) {
  PilotLink link(8);
  EXPECT_FALSE(link.current().born_s);
  EXPECT_TRUE(link.current().setpoint.no_force);
  // Server clock = ours - 5 s. Sent at 20.0, stepped at our 20.15 (server 15.15), back at
  // 20.30; the robot state was 0.02 s old at the step.
  link.on_sent(1, 20.0);
  ASSERT_TRUE(link.on_reply(reply(1, 15.15, 0.02), 20.30));
  const PilotLink::Current c = link.current();
  ASSERT_TRUE(c.born_s);
  EXPECT_NEAR(*c.born_s, 20.13, 1e-9);
  EXPECT_FALSE(c.setpoint.no_force);
  EXPECT_EQ(c.setpoint.u_target_mps.x(), 0.5);
  EXPECT_NEAR(*link.clock_offset_s(), -5.0, 1e-9);
}

TEST(PilotLinkTest, RepliesThatCannotBeRenderedRenderNothing) {
  PilotLink link(8);
  std::uint64_t seq = 0;
  const auto after = [&](v1::GuidanceReply r) {
    link.on_sent(++seq, 1.0);
    r.set_seq(seq);
    link.on_reply(r, 1.1);
    return link.current().setpoint.no_force;
  };
  v1::GuidanceReply r = reply(0, 1.05);
  EXPECT_FALSE(after(r));
  r.set_at_goal(true);
  EXPECT_TRUE(after(r));
  r = reply(0, 1.05);
  r.set_robot_lost(true);
  EXPECT_TRUE(after(r));
  r = reply(0, 1.05);
  r.set_k_f(NAN);
  EXPECT_TRUE(after(r));
  r = reply(0, 1.05);
  r.set_planning(true);
  EXPECT_TRUE(after(r));
  r = reply(0, 1.05);
  r.set_max_force_n(0.0);  // A server that sends no bound: no force past an unknown bound.
  EXPECT_TRUE(after(r));
}

TEST(ForceScaleTest, ASetpointFadesOnlyOnceOlderThanTheLimit) {
  const auto born = Clock::now();
  using std::chrono::milliseconds;
  EXPECT_EQ(force_scale(born, born + milliseconds(499), milliseconds(500), milliseconds(200)), 1.0);
  EXPECT_NEAR(force_scale(born, born + milliseconds(600), milliseconds(500), milliseconds(200)),
              0.5, 1e-9);
  EXPECT_EQ(force_scale(born, born + milliseconds(701), milliseconds(500), milliseconds(200)), 0.0);
}

}  // namespace
}  // namespace conav::clients
