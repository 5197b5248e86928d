// What a starting server takes up from its store, at a handed-in wall time.
#include "server/session/store_take_up.h"

#include <gtest/gtest.h>

#include "server/core/geometry/scenario.h"
#include "server/session/credentials.h"
#include "tests/server/session/memory_store.h"

namespace conav::session {
namespace {

SessionRecord stored(const std::string& id, double written_unix_s, double idle_since_unix_s) {
  const geometry::Scenario s = geometry::builtin_scenario("default");
  SessionRecord r;
  r.id = id;
  r.token_hash = to_hex(hash_secret("t" + id));
  r.watch_hash = to_hex(hash_secret("w" + id));
  r.owner = "ops";
  r.map_id = "default";
  r.map = s.map;
  r.start = s.start;
  r.goal = s.goal;
  r.tree_start = s.start;
  r.written_unix_s = written_unix_s;
  r.idle_since_unix_s = idle_since_unix_s;
  return r;
}

// Breaking it looks like: a session idle past its TTL coming back (downtime not counted), a
// streaming one deleted, or a garbled record lost without a word.
TEST(StoreTakeUpTest, IdleTimeCountsTheDowntimeAndOnlyThePastTtlExpire) {
  MemoryStore store;
  // s-live was streaming when its server stopped (no idle_since): idle since its last record.
  store.apply({{stored("s-live", 1000.0, 0.0), stored("s-idle", 1000.0, 950.0),
                stored("s-old", 500.0, 400.0)},
               {},
               {{"m1", "room", "ops", geometry::builtin_scenario("default").map}},
               {}});
  store.put_raw("s-garbled", "{not json");
  const StoreTakeUp t = StoreTakeUp::read(store, 100.0, 1030.0);
  ASSERT_EQ(t.maps.size(), 1u);
  ASSERT_EQ(t.sessions.size(), 2u);
  for (const auto& [record, idle_s] : t.sessions) {
    if (record.id == "s-live") {
      EXPECT_DOUBLE_EQ(idle_s, 30.0);
    } else {
      EXPECT_EQ(record.id, "s-idle");
      EXPECT_DOUBLE_EQ(idle_s, 80.0);
    }
  }
  EXPECT_EQ(t.expired, std::vector<std::string>{"s-old"}) << "630 s idle, past its 100 s";
  EXPECT_EQ(t.unreadable, std::vector<std::string>{"s-garbled"});
  EXPECT_DOUBLE_EQ(idle_seconds(stored("x", 10.0, 0.0), 5.0), 0.0) << "never negative";
}

TEST(StoreTakeUpTest, ASharedStoresSessionsAreLeftForTheReplicaAskedForThem) {
  MemoryStore store;
  store.set_shared(true);
  store.apply({{stored("s1", 1000.0, 0.0)}, {}, {}, {}});
  const StoreTakeUp t = StoreTakeUp::read(store, 100.0, 1010.0);
  EXPECT_TRUE(t.sessions.empty());
  EXPECT_TRUE(t.expired.empty());
}

}  // namespace
}  // namespace conav::session
