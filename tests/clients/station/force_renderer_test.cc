// The station's rendering as the station runs it: a reply through the PilotLink (the wire's
// set-point), the stylus through the mapping, then ForceRenderer, with the time handed in.
#include "clients/station/force_renderer.h"

#include <gtest/gtest.h>

namespace conav::clients {
namespace {

using namespace std::chrono_literals;

/// What a link holding one reply, born at `t`, hands the renderer: the robot at heading 0 and
/// the spring's set-point u_cbf = (0, 0) with k_f = 10.
PilotLink::Current current_with(Clock::time_point t, double max_force_n, bool no_force = false) {
  PilotLink link(8);
  const double s = steady_seconds(t);
  link.on_sent(1, s);
  v1::GuidanceReply reply;
  reply.set_seq(1);
  reply.set_server_stamp_s(s);  // Sent, stepped and received at one instant: offset 0.
  reply.set_k_f(10.0);
  reply.set_k_v(1.0);
  reply.set_k_omega(1.0);
  reply.set_zero_command_mps(1e-6);
  reply.set_max_force_n(max_force_n);
  reply.set_no_force(no_force);
  EXPECT_TRUE(link.on_reply(reply, s).has_value());
  return link.current();
}

/// The stylus 2 cm past the deadband, forward: 0.24 m/s with the default mapping.
const Eigen::Vector3d kForward(0.004 + 0.02, 0.0, 0.0);

TEST(ForceRendererTest, TheSpringPullsTheStylusBackTowardTheSetpoint) {
  const auto t = Clock::now();
  ForceRenderer r({});
  const auto out = r.render(kForward, current_with(t, 25.0), t);
  // F = k_f (u_cbf - u_ref) = 10 (0 - 0.24) along x: 2.4 N back toward the pilot.
  EXPECT_NEAR(out.force_n.x(), -2.4, 1e-9);
  EXPECT_NEAR(out.force_n.y(), 0.0, 1e-9);
  ASSERT_TRUE(out.setpoint_age_s.has_value());
  EXPECT_NEAR(*out.setpoint_age_s, 0.0, 1e-6);
  EXPECT_FALSE(out.fading_changed.has_value());
  // Released to its centre: u_ref = 0, no force (Algorithm 1, line 8).
  EXPECT_EQ(r.render(Eigen::Vector3d::Zero(), current_with(t, 25.0), t).force_n,
            Eigen::Vector3d::Zero());
}

// Breaking it looks like: 2.4 N here, the station clamping to a constant of its own (25 N)
// whatever the server's guidance.max_force_n says.
TEST(ForceRendererTest, TheServersMaxForceBoundsWhatTheDeviceIsTold) {
  const auto t = Clock::now();
  ForceRenderer r({});
  EXPECT_NEAR(r.render(kForward, current_with(t, 2.0), t).force_n.x(), -2.0, 1e-9);
  EXPECT_EQ(r.render(kForward, current_with(t, 0.0), t).force_n, Eigen::Vector3d::Zero())
      << "a reply without a positive bound renders nothing";
}

TEST(ForceRendererTest, TheDeviceLimitAndTheGainComeAfterTheServersBound) {
  const auto t = Clock::now();
  const Eigen::Vector3d full(0.08, 0.0, 0.0);  // Past the speed limit: u_ref = 1 m/s, F = 10 N.
  ForceRenderer plain({});
  EXPECT_NEAR(plain.render(full, current_with(t, 25.0), t).force_n.x(), -3.3, 1e-9)
      << "a Geomagic Touch's peak";
  ForceRenderer::Options o;
  o.mapping.force_gain = 0.5;
  ForceRenderer halved(o);
  EXPECT_NEAR(halved.render(full, current_with(t, 4.0), t).force_n.x(), -2.0, 1e-9)
      << "bounded to 4 N, then halved";
}

TEST(ForceRendererTest, AnAgingSetpointFadesOnceAndComesBackWhenFresh) {
  const auto t = Clock::now();
  ForceRenderer r({});  // Stale after 500 ms, a 200 ms ramp.
  const PilotLink::Current current = current_with(t, 25.0);
  EXPECT_NEAR(r.render(kForward, current, t + 400ms).force_n.x(), -2.4, 1e-9);
  const auto half = r.render(kForward, current, t + 600ms);
  EXPECT_NEAR(half.force_n.x(), -1.2, 1e-6) << "half way down the ramp";
  ASSERT_TRUE(half.fading_changed.has_value());
  EXPECT_TRUE(*half.fading_changed);
  EXPECT_NEAR(*half.setpoint_age_s, 0.6, 1e-6);
  const auto gone = r.render(kForward, current, t + 800ms);
  EXPECT_EQ(gone.force_n, Eigen::Vector3d::Zero());
  EXPECT_FALSE(gone.fading_changed.has_value()) << "said once";
  const auto back = r.render(kForward, current_with(t + 900ms, 25.0), t + 900ms);
  EXPECT_NEAR(back.force_n.x(), -2.4, 1e-9);
  ASSERT_TRUE(back.fading_changed.has_value());
  EXPECT_FALSE(*back.fading_changed);
}

TEST(ForceRendererTest, NoReplyOrANoForceReplyRendersNothing) {
  const auto t = Clock::now();
  ForceRenderer r({});
  const PilotLink empty(8);
  const auto none = r.render(kForward, empty.current(), t);
  EXPECT_EQ(none.force_n, Eigen::Vector3d::Zero());
  EXPECT_FALSE(none.setpoint_age_s.has_value());
  EXPECT_EQ(r.render(kForward, current_with(t, 25.0, true), t).force_n, Eigen::Vector3d::Zero());
}

}  // namespace
}  // namespace conav::clients
