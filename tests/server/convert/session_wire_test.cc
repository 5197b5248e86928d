#include "server/convert/session_wire.h"

#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "proto/convert/wire_error.h"
#include "proto/convert/wire_limits.h"

namespace conav::convert {
namespace {

using ::testing::HasSubstr;

std::string refusal(const std::function<void()>& f) {
  try {
    f();
  } catch (const WireError& e) {
    return e.what();
  }
  return "(accepted)";
}

TEST(SessionWireTest, ACreateRequestGetsTheServersParametersWithTheClientsOverrides) {
  session::ServerParams defaults;
  defaults.planner.seed = 7;
  defaults.guidance.k_f = 6.0;
  v1::CreateSessionRequest req;
  req.mutable_start()->set_x_m(1);
  req.mutable_goal()->set_x_m(9);
  req.mutable_guidance()->set_k_f(3.0);
  const session::SessionRequest r = from_proto(req, defaults);
  EXPECT_EQ(r.map_id, kDefaultMapId);
  EXPECT_EQ(r.start.x, 1);
  EXPECT_EQ(r.goal.x, 9);
  EXPECT_EQ(r.planner.seed, 7u);
  EXPECT_EQ(r.guidance.k_f, 3.0);
  req.set_map_id("trap");
  EXPECT_EQ(from_proto(req, defaults).map_id, "trap");
  req.mutable_goal()->set_y_m(NAN);
  EXPECT_THAT(refusal([&] { from_proto(req, defaults); }), HasSubstr("goal must be finite"));
}

TEST(SessionWireTest, PathIdIsAbsentWithoutAPathAndZeroIsARealNode) {
  session::SessionInfo info;
  v1::SessionInfo out;
  fill(info, &out);
  EXPECT_FALSE(out.has_path_id());
  EXPECT_EQ(out.state(), v1::SESSION_STATE_PLANNING);
  info.path_id = 0;
  info.state = session::SessionState::kAtGoal;
  out.Clear();
  fill(info, &out);
  ASSERT_TRUE(out.has_path_id());
  EXPECT_EQ(out.path_id(), 0u);
  EXPECT_EQ(out.state(), v1::SESSION_STATE_AT_GOAL);
}

v1::UpdateObstaclesRequest obstacles(std::size_t n) {
  v1::UpdateObstaclesRequest r;
  for (std::size_t i = 0; i < n; ++i) {
    v1::DynamicObstacle* o = r.add_obstacles();
    o->set_id(static_cast<std::uint32_t>(i));
    o->mutable_circle()->set_x_m(1.0 + static_cast<double>(i));
    o->mutable_circle()->set_radius_m(0.3);
    o->mutable_velocity_mps()->set_y(0.5);
  }
  return r;
}

TEST(SessionWireTest, DynamicObstaclesRoundTripAndEachRuleIsChecked) {
  const DynamicObstacles in = from_proto(obstacles(kMaxDynamicObstacles));
  ASSERT_EQ(in.size(), kMaxDynamicObstacles);
  EXPECT_EQ(in[2].first, 2u);
  EXPECT_EQ(in[2].second.center.x(), 3.0);
  EXPECT_EQ(in[2].second.velocity_mps.y(), 0.5);
  v1::SessionSnapshot snap;
  fill(in, snap.mutable_obstacles());
  EXPECT_EQ(snap.obstacles(2).circle().radius_m(), 0.3);

  EXPECT_THAT(refusal([] { from_proto(obstacles(kMaxDynamicObstacles + 1)); }),
              HasSubstr("at most 1000 dynamic obstacles"));
  auto bad = obstacles(2);
  bad.mutable_obstacles(1)->mutable_velocity_mps()->set_x(NAN);
  EXPECT_THAT(refusal([&] { from_proto(bad); }), HasSubstr("obstacle 1 has a non-finite value"));
  bad = obstacles(2);
  bad.mutable_obstacles(0)->mutable_circle()->set_radius_m(0.0);
  EXPECT_THAT(refusal([&] { from_proto(bad); }), HasSubstr("needs a positive radius"));
  bad = obstacles(2);
  bad.mutable_obstacles(0)->mutable_circle()->set_y_m(-2e6);
  EXPECT_THAT(refusal([&] { from_proto(bad); }), HasSubstr("beyond"));
}

TEST(SessionWireTest, WatchRatesOutsideTheirRangeAreRefused) {
  v1::WatchRequest w;
  EXPECT_EQ(watch_period(w), std::chrono::milliseconds(100));  // 0 means 10 Hz.
  w.set_rate_hz(kMaxWatchRateHz);
  EXPECT_EQ(watch_period(w), std::chrono::milliseconds(20));
  for (double bad : {-1.0, 50.5, static_cast<double>(NAN), static_cast<double>(INFINITY)}) {
    w.set_rate_hz(bad);
    EXPECT_THAT(refusal([&] { watch_period(w); }), HasSubstr("rate_hz must be in (0, 50]"));
  }
}

}  // namespace
}  // namespace conav::convert
