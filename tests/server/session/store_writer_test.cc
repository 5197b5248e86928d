#include "server/session/store_writer.h"

#include <chrono>
#include <thread>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "server/core/geometry/scenario.h"
#include "tests/server/session/memory_store.h"

namespace conav::session {
namespace {

using ::testing::HasSubstr;
using namespace std::chrono_literals;

std::shared_ptr<Session> make_session(const std::string& id, const Clock& clock) {
  const geometry::Scenario s = geometry::builtin_scenario("default");
  return std::make_shared<Session>(id, "token-" + id, "watch-" + id, "ops", "default", s,
                                   Session::Settings{}, clock);
}

/// A writer that only writes when flush() is called (its period is an hour).
struct Fixture {
  ManualClock clock;
  MemoryStore store;
  std::vector<std::shared_ptr<Session>> sessions;
  std::vector<std::pair<std::string, bool>> reports;
  std::mutex mutex;
  StoreWriter writer{store, clock,
                     [this] {
                       const std::lock_guard lock(mutex);
                       return sessions;
                     },
                     [this](const std::string& line, bool error) {
                       const std::lock_guard lock(mutex);
                       reports.emplace_back(line, error);
                     },
                     std::chrono::hours(1)};
  void add(std::shared_ptr<Session> s) {
    const std::lock_guard lock(mutex);
    sessions.push_back(std::move(s));
  }
};

TEST(StoreWriterTest, WritesASessionOnlyWhenItChanged) {
  Fixture f;
  f.add(make_session("s1", f.clock));
  ASSERT_TRUE(f.writer.flush());
  EXPECT_EQ(f.store.batches(), 1u);
  ASSERT_TRUE(f.store.load_session("s1"));
  ASSERT_TRUE(f.writer.flush());
  EXPECT_EQ(f.store.batches(), 1u) << "nothing changed: nothing written";
  f.sessions[0]->drive({{1.5, 2.5, 0.25}, 0.0, 0.0});
  ASSERT_TRUE(f.writer.flush());
  EXPECT_EQ(f.store.batches(), 2u);
  const SessionRecord r = *f.store.load_session("s1");
  EXPECT_EQ(r.robot_pose.x, 1.5);
  EXPECT_EQ(r.robot_pose.theta, 0.25);
  EXPECT_EQ(r.token_hash, to_hex(hash_secret("token-s1"))) << "the hash, never the token";
  EXPECT_EQ(f.writer.stats().records, 2u);
  EXPECT_EQ(f.writer.stats().lag_s, 0.0);
}

TEST(StoreWriterTest, ObstaclesAndStreamsAreChangesThatMatter) {
  Fixture f;
  f.add(make_session("s1", f.clock));
  ASSERT_TRUE(f.writer.flush());
  f.sessions[0]->set_obstacles({{3, {{4.0, 4.0}, 0.3, {0.1, 0.0}}}});
  ASSERT_TRUE(f.writer.flush());
  EXPECT_EQ(f.store.load_session("s1")->obstacles.size(), 1u);
  EXPECT_GT(f.store.load_session("s1")->idle_since_unix_s, 0.0) << "idle";
  ASSERT_TRUE(f.sessions[0]->attach_robot());
  ASSERT_TRUE(f.writer.flush());
  EXPECT_EQ(f.store.load_session("s1")->idle_since_unix_s, 0.0) << "a stream is attached";
  // The sensed set is not kept: it expires in half a second and the laser sends it again.
  f.sessions[0]->set_sensed_obstacles({{9, {{6.0, 6.0}, 0.3, {0.0, 0.0}}}});
  f.writer.flush();
  EXPECT_EQ(f.store.load_session("s1")->obstacles.size(), 1u);
}

TEST(StoreWriterTest, RemovedAndClosedSessionsLeaveTheStoreAndStayOut) {
  Fixture f;
  f.add(make_session("s1", f.clock));
  f.add(make_session("s2", f.clock));
  ASSERT_TRUE(f.writer.flush());
  EXPECT_EQ(f.store.session_count(), 2u);
  f.sessions[0]->close();
  f.writer.removed("s1");
  f.sessions[0]->drive({{1.0, 1.0, 0.0}, 0.0, 0.0});  // A late change of a closed session.
  ASSERT_TRUE(f.writer.flush());
  EXPECT_FALSE(f.store.load_session("s1"));
  EXPECT_TRUE(f.store.load_session("s2"));
  ASSERT_TRUE(f.writer.flush());
  EXPECT_FALSE(f.store.load_session("s1"));
}

TEST(StoreWriterTest, AFailingStoreKeepsTheChangesSaysSoOnceAndCatchesUp) {
  Fixture f;
  f.add(make_session("s1", f.clock));
  f.store.set_failing(true);
  EXPECT_FALSE(f.writer.flush());
  f.sessions[0]->drive({{2.0, 3.0, 0.0}, 0.0, 0.0});
  EXPECT_FALSE(f.writer.flush());
  f.writer.map_stored({"map-a", "room", "ops", geometry::builtin_scenario("default").map});
  EXPECT_FALSE(f.writer.flush());
  f.clock.advance(20ms);
  const StoreWriter::Stats failing = f.writer.stats();
  EXPECT_TRUE(failing.failing);
  EXPECT_EQ(failing.failures, 3u);
  EXPECT_DOUBLE_EQ(failing.lag_s, 0.02) << "the oldest change waits, since the first failure";
  ASSERT_EQ(f.reports.size(), 1u) << "one line when it starts failing, not one per batch";
  EXPECT_TRUE(f.reports[0].second);
  EXPECT_THAT(f.reports[0].first, HasSubstr("made to fail"));

  f.store.set_failing(false);
  ASSERT_TRUE(f.writer.flush());
  ASSERT_EQ(f.reports.size(), 2u);
  EXPECT_FALSE(f.reports[1].second);
  EXPECT_THAT(f.reports[1].first, HasSubstr("writing again"));
  EXPECT_EQ(f.store.load_session("s1")->robot_pose.x, 2.0) << "the newest record";
  EXPECT_EQ(f.store.load_maps().size(), 1u);
  EXPECT_FALSE(f.writer.stats().failing);
  EXPECT_EQ(f.writer.stats().lag_s, 0.0);
}

TEST(StoreWriterTest, ItsThreadWritesEveryPeriodAndMapsGoThrough) {
  SteadyClock clock;
  MemoryStore store;
  auto s = make_session("s1", clock);
  {
    StoreWriter writer(
        store, clock, [&] { return std::vector{s}; }, nullptr, 10ms);
    const auto deadline = std::chrono::steady_clock::now() + 5s;
    while (!store.load_session("s1") && std::chrono::steady_clock::now() < deadline) {
      std::this_thread::sleep_for(5ms);
    }
    ASSERT_TRUE(store.load_session("s1")) << "written by the thread, without flush()";
    writer.map_stored({"map-a", "room", "ops", geometry::builtin_scenario("default").map});
    writer.map_removed("map-a");
    writer.map_stored({"map-b", "hall", "ops", geometry::builtin_scenario("default").map});
    s->drive({{4.0, 4.0, 0.0}, 0.0, 0.0});
  }  // The destructor's last flush.
  EXPECT_EQ(store.load_session("s1")->robot_pose.x, 4.0);
  const std::vector<MapRecord> maps = store.load_maps();
  ASSERT_EQ(maps.size(), 1u);
  EXPECT_EQ(maps[0].id, "map-b");
}

}  // namespace
}  // namespace conav::session
