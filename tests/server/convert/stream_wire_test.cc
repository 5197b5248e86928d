#include "server/convert/stream_wire.h"

#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "proto/convert/reply_wire.h"
#include "proto/convert/wire_limits.h"

namespace conav::convert {
namespace {

using ::testing::HasSubstr;
using ::testing::IsEmpty;

v1::PilotCommand unicycle(double v, double w) {
  v1::PilotCommand c;
  c.set_speed_mps(v);
  c.set_yaw_rate_radps(w);
  return c;
}

TEST(StreamWireTest, PilotCommandsAreCheckedAgainstEachLimit) {
  EXPECT_THAT(pilot_command_problem(unicycle(0.5, -1.0)).message, IsEmpty());
  EXPECT_FALSE(pilot_command_problem(unicycle(0.5, -1.0)));
  EXPECT_EQ(pilot_command_problem(unicycle(NAN, 0)).reason, "non_finite");
  EXPECT_EQ(pilot_command_problem(unicycle(11, 0)).reason, "out_of_range");
  EXPECT_THAT(pilot_command_problem(unicycle(NAN, 0)).message, HasSubstr("must be finite"));
  EXPECT_THAT(pilot_command_problem(unicycle(0, -INFINITY)).message, HasSubstr("must be finite"));
  EXPECT_THAT(pilot_command_problem(unicycle(-kMaxCommandSpeedMps - 0.1, 0)).message,
              HasSubstr("at most 10"));
  EXPECT_THAT(pilot_command_problem(unicycle(0, kMaxCommandYawRateRadps + 1)).message,
              HasSubstr("yaw_rate_radps is 21"));
  v1::PilotCommand planar;
  planar.mutable_velocity_mps()->set_x(6);
  planar.mutable_velocity_mps()->set_y(8);
  EXPECT_THAT(pilot_command_problem(planar).message, IsEmpty());  // |u| = 10.
  planar.mutable_velocity_mps()->set_y(8.1);
  EXPECT_THAT(pilot_command_problem(planar).message, HasSubstr("velocity_mps is"));
  planar.mutable_velocity_mps()->set_y(NAN);
  EXPECT_THAT(pilot_command_problem(planar).message, HasSubstr("velocity_mps must be finite"));
  planar.mutable_velocity_mps()->set_y(8);
  const session::PilotInput in = from_proto(planar);
  EXPECT_TRUE(in.planar);
  EXPECT_EQ(in.velocity_mps, Eigen::Vector2d(6, 8));
  EXPECT_FALSE(from_proto(unicycle(0.5, 1)).planar);
}

TEST(StreamWireTest, RobotStatesAreChecked) {
  v1::RobotState s;
  s.mutable_pose()->set_x_m(3);
  s.set_speed_mps(0.4);
  EXPECT_THAT(robot_state_problem(s).message, IsEmpty());
  EXPECT_EQ(from_proto(s).pose.x, 3);
  EXPECT_EQ(from_proto(s).speed_mps, 0.4);
  s.set_yaw_rate_radps(NAN);
  EXPECT_THAT(robot_state_problem(s).message, HasSubstr("must be finite"));
  s.set_yaw_rate_radps(0);
  s.mutable_pose()->set_y_m(kMaxCoordinateM * 2);
  EXPECT_THAT(robot_state_problem(s).message, HasSubstr("is beyond"));
}

TEST(StreamWireTest, AGuidanceReplyCarriesTheOutputBackUnchanged) {
  session::PilotResult r;
  guidance::GuidanceOutput& o = r.out;
  o.force_n = {1.5, -2};
  o.raw_force_n = {1.5, -2.5};
  o.haptic = {0.25, -0.75};
  o.u_clf_mps = {0.3, 0.1};
  o.u_cbf_mps = {0.2, 0.05};
  o.temp_goal_m = {4, 5};
  o.path_id = 0;  // The root: a real node, so present.
  o.new_path = true;
  o.qp_infeasible = true;
  v1::GuidanceReply reply;
  fill(r, &reply);
  EXPECT_FALSE(reply.planning());
  ASSERT_TRUE(reply.has_path_id());
  const guidance::GuidanceOutput back = guidance_output(reply);
  EXPECT_EQ(back.force_n, o.force_n);
  EXPECT_EQ(back.raw_force_n, o.raw_force_n);
  EXPECT_EQ(back.haptic.angular_n, -0.75);
  EXPECT_EQ(back.u_cbf_mps, o.u_cbf_mps);
  EXPECT_EQ(back.temp_goal_m, o.temp_goal_m);
  EXPECT_EQ(back.path_id, 0u);
  EXPECT_TRUE(back.new_path);
  EXPECT_TRUE(back.qp_infeasible);
  EXPECT_FALSE(back.at_goal);

  session::PilotResult planning;
  planning.planning = true;
  v1::GuidanceReply p;
  fill(planning, &p);
  EXPECT_TRUE(p.planning());
  EXPECT_FALSE(p.has_path_id()) << "no path while planning, and never 0 for it";
  EXPECT_EQ(guidance_output(p).path_id, planning::kNoNode);
}

TEST(StreamWireTest, DriveResultsGoOutAsTheyAre) {
  session::DriveResult d;
  d.speed_mps = 0.5;
  d.yaw_rate_radps = -0.25;
  d.velocity_mps = {0.5, 0};
  d.pilot_stale = false;
  d.shielded = true;
  v1::DriveCommand c;
  fill(d, &c);
  EXPECT_TRUE(c.shielded());
  EXPECT_EQ(c.speed_mps(), 0.5);
  EXPECT_EQ(c.yaw_rate_radps(), -0.25);
  EXPECT_EQ(c.velocity_mps().x(), 0.5);
  EXPECT_FALSE(c.pilot_stale());
}

TEST(StreamWireTest, TheSetPointsCbfModelAndLookaheadComeBackForTheStation) {
  session::PilotResult r;
  r.setpoint.lookahead_m = 0.2;
  r.setpoint.heading_rad = 0.5;
  v1::GuidanceReply reply;
  fill(r, &reply);
  EXPECT_EQ(reply.cbf_model(), v1::CBF_MODEL_LOOKAHEAD);
  EXPECT_EQ(setpoint(reply).lookahead_m, 0.2);
  EXPECT_FALSE(setpoint(reply).no_force);
  reply.set_cbf_lookahead_m(-1.0);  // A look-ahead model without a usable l renders nothing.
  EXPECT_TRUE(setpoint(reply).no_force);
  reply.set_cbf_model(v1::CBF_MODEL_POINT);  // The point model ignores l.
  EXPECT_EQ(setpoint(reply).lookahead_m, 0.0);
  EXPECT_FALSE(setpoint(reply).no_force);
}

}  // namespace
}  // namespace conav::convert
