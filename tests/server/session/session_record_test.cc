#include "server/session/session_record.h"

#include <cmath>
#include <random>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "server/session/credentials.h"

namespace conav::session {
namespace {

using ::testing::HasSubstr;

/// A record with awkward values everywhere: doubles that print long, a large path id.
SessionRecord awkward() {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-10.0, 10.0);
  SessionRecord r;
  r.id = "s0123abc";
  r.token_hash = to_hex(hash_secret("token"));
  r.watch_hash = to_hex(hash_secret("watch"));
  r.owner = "ops";
  r.map_id = "map-00ff00ff00ff";
  r.map.bounds = {0.0, 0.0, 10.0 + 1e-13, 10.0 / 3.0};
  r.map.obstacles = {{{u(rng), u(rng)}, 0.1 + std::abs(u(rng))}, {{1.0 / 3.0, 2.0 / 7.0}, 0.5}};
  r.start = {u(rng), u(rng), u(rng)};
  r.goal = {9.0, 5.0, -M_PI};
  r.tree_start = {u(rng), u(rng), u(rng)};
  r.planner.max_nodes = 20'000;
  r.planner.seed = 4'000'000'000u;
  r.planner.start_bias = 1.0 / 3.0;
  r.guidance.mode = guidance::GuidanceMode::kClfOnly;
  r.guidance.cbf_model = guidance::CbfModel::kLookahead;
  r.guidance.k_f = u(rng);
  r.guidance.shield = true;
  r.guidance.lookahead_points = 33;
  r.state = SessionState::kAtGoal;
  r.failure = "why \"quoted\"\n";
  r.path_id = 19'999;
  r.robot_pose = {u(rng), u(rng), u(rng)};
  r.obstacles = {{7, {{u(rng), u(rng)}, 0.3, {u(rng), u(rng)}}}};
  r.idle_since_unix_s = 1.7e9 + 0.123456789;
  r.written_unix_s = 1.7e9 + 1.5;
  return r;
}

void expect_same_pose(const geometry::Pose2& a, const geometry::Pose2& b) {
  EXPECT_EQ(a.x, b.x);  // Exactly: the tree is regrown from these.
  EXPECT_EQ(a.y, b.y);
  EXPECT_EQ(a.theta, b.theta);
}

TEST(SessionRecordTest, EveryFieldComesBackExactly) {
  const SessionRecord r = awkward();
  const SessionRecord back = session_record_from_json(to_json(r));
  EXPECT_EQ(back.id, r.id);
  EXPECT_EQ(back.token_hash, r.token_hash);
  EXPECT_EQ(back.watch_hash, r.watch_hash);
  EXPECT_EQ(back.owner, r.owner);
  EXPECT_EQ(back.map_id, r.map_id);
  EXPECT_EQ(back.map.bounds.x_max, r.map.bounds.x_max);
  EXPECT_EQ(back.map.bounds.y_max, r.map.bounds.y_max);
  ASSERT_EQ(back.map.obstacles.size(), 2u);
  EXPECT_EQ(back.map.obstacles[0].center, r.map.obstacles[0].center);
  EXPECT_EQ(back.map.obstacles[1].radius_m, r.map.obstacles[1].radius_m);
  expect_same_pose(back.start, r.start);
  expect_same_pose(back.goal, r.goal);
  expect_same_pose(back.tree_start, r.tree_start);
  expect_same_pose(back.robot_pose, r.robot_pose);
  EXPECT_EQ(back.planner.max_nodes, 20'000u);
  EXPECT_EQ(back.planner.seed, 4'000'000'000u);
  EXPECT_EQ(back.planner.start_bias, r.planner.start_bias);
  EXPECT_EQ(back.guidance.mode, guidance::GuidanceMode::kClfOnly);
  EXPECT_EQ(back.guidance.cbf_model, guidance::CbfModel::kLookahead);
  EXPECT_EQ(back.guidance.k_f, r.guidance.k_f);
  EXPECT_TRUE(back.guidance.shield);
  EXPECT_EQ(back.guidance.lookahead_points, 33u);
  EXPECT_EQ(back.state, SessionState::kAtGoal);
  EXPECT_EQ(back.failure, r.failure);
  EXPECT_EQ(back.path_id, 19'999u);
  ASSERT_EQ(back.obstacles.size(), 1u);
  EXPECT_EQ(back.obstacles[0].first, 7u);
  EXPECT_EQ(back.obstacles[0].second.center, r.obstacles[0].second.center);
  EXPECT_EQ(back.obstacles[0].second.velocity_mps, r.obstacles[0].second.velocity_mps);
  EXPECT_EQ(back.idle_since_unix_s, r.idle_since_unix_s);
  EXPECT_EQ(back.written_unix_s, r.written_unix_s);
  // And the text is stable: the same record twice, the same bytes.
  EXPECT_EQ(to_json(back), to_json(r));
}

TEST(SessionRecordTest, NoPathIsKeptAsNoPath) {
  SessionRecord r = awkward();
  r.path_id = planning::kNoNode;
  EXPECT_EQ(session_record_from_json(to_json(r)).path_id, planning::kNoNode);
  EXPECT_THAT(to_json(r), HasSubstr("\"path_id\":-1"));
}

TEST(SessionRecordTest, MissingParameterKeysKeepTheirDefaults) {
  // A record written before a guidance key existed still reads.
  std::string text = to_json(awkward());
  const std::string key = "\"shield_accel_mps2\":";
  const std::size_t at = text.find(key);
  ASSERT_NE(at, std::string::npos);
  const std::size_t end = text.find(',', at);
  text.erase(at, end - at + 1);
  EXPECT_EQ(session_record_from_json(text).guidance.shield_accel_mps2,
            guidance::GuidanceParams{}.shield_accel_mps2);
}

TEST(SessionRecordTest, MalformedRecordsAreClearErrors) {
  const auto error = [](const std::string& text) {
    try {
      session_record_from_json(text);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_THAT(error("not json"), HasSubstr("session record"));
  EXPECT_THAT(error("[1, 2]"), HasSubstr("not a JSON object"));
  EXPECT_THAT(error("{}"), HasSubstr("schema"));
  std::string text = to_json(awkward());
  EXPECT_THAT(error(std::string(text).replace(text.find("\"schema\":1"), 10, "\"schema\":9")),
              HasSubstr("newer"));
  EXPECT_THAT(error(std::string(text).replace(text.find("\"at_goal\""), 9, "\"dancing\"")),
              HasSubstr("dancing"));
  const std::string hash = awkward().token_hash;
  EXPECT_THAT(error(std::string(text).replace(text.find(hash), hash.size(), "abc")),
              HasSubstr("64 hex"));
  const std::size_t x = text.find("\"robot_pose\":[") + 14;
  EXPECT_THAT(error(std::string(text).insert(x, "null,")), HasSubstr("session record"));
}

TEST(SessionRecordTest, StatesHaveStableNames) {
  for (SessionState s : {SessionState::kPlanning, SessionState::kReady, SessionState::kFailed,
                         SessionState::kAtGoal}) {
    EXPECT_EQ(parse_session_state(to_string(s)), s);
  }
  EXPECT_EQ(to_string(SessionState::kAtGoal), "at_goal");
  EXPECT_THROW(parse_session_state("done"), std::invalid_argument);
}

TEST(SessionRecordTest, MapRecordsComeBack) {
  MapRecord m{"map-1", "room", "ops", awkward().map};
  const MapRecord back = map_record_from_json(to_json(m));
  EXPECT_EQ(back.id, "map-1");
  EXPECT_EQ(back.name, "room");
  EXPECT_EQ(back.owner, "ops");
  EXPECT_EQ(back.map.obstacles.size(), 2u);
  EXPECT_THROW(map_record_from_json("{\"schema\":1}"), std::invalid_argument);
}

TEST(SessionRecordTest, HashesRoundTripThroughHex) {
  const SecretHash h = hash_secret("x");
  EXPECT_EQ(hash_from_hex(to_hex(h)), h);
  EXPECT_EQ(to_hex(h).size(), 64u);
  EXPECT_THROW(hash_from_hex("zz" + to_hex(h).substr(2)), std::invalid_argument);
  EXPECT_THROW(hash_from_hex("ab"), std::invalid_argument);
}

}  // namespace
}  // namespace conav::session
