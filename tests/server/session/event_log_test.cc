#include "server/session/event_log.h"

#include <gtest/gtest.h>

namespace conav::session {
namespace {

SessionEvent new_path(planning::NodeId id) { return {SessionEvent::Kind::kNewPath, id}; }

TEST(EventLogTest, EachCursorReadsInOrderOnceAndCursorsDoNotStealFromEachOther) {
  EventLog log;
  log.push({SessionEvent::Kind::kReady});
  log.push(new_path(7));
  std::uint64_t watch = 0, page = 0;
  const auto events = log.since(&watch);
  ASSERT_EQ(events.size(), 2u);
  EXPECT_EQ(events[0].kind, SessionEvent::Kind::kReady);
  EXPECT_EQ(events[1].path_id, 7u);
  EXPECT_TRUE(log.since(&watch).empty());
  EXPECT_EQ(log.since(&page).size(), 2u) << "another observer still sees both";
  log.push({SessionEvent::Kind::kAtGoal});
  ASSERT_EQ(log.since(&watch).size(), 1u);
  std::uint64_t late = log.next();
  EXPECT_TRUE(log.since(&late).empty()) << "next() skips what came before";
}

TEST(EventLogTest, WhenFullTheOldestAreDropped) {
  EventLog log;
  for (planning::NodeId i = 0; i < EventLog::kCapacity + 5; ++i) log.push(new_path(i));
  std::uint64_t cursor = 0;
  const auto events = log.since(&cursor);
  ASSERT_EQ(events.size(), EventLog::kCapacity);
  EXPECT_EQ(events.front().path_id, 5u);
  EXPECT_EQ(events.back().path_id, EventLog::kCapacity + 4);
  EXPECT_EQ(cursor, EventLog::kCapacity + 5);
}

TEST(EventLogTest, EventsAreDescribedForPeopleAndNamedForScripts) {
  using Kind = SessionEvent::Kind;
  EXPECT_EQ(describe({Kind::kNewPath, 17}, ""), "new path 17");
  EXPECT_EQ(describe({Kind::kAtGoal}, ""), "at goal");
  EXPECT_EQ(describe({Kind::kReady}, ""), "ready");
  EXPECT_EQ(describe({Kind::kFailed}, "no way"), "failed: no way");
  EXPECT_EQ(describe({Kind::kPilotStale}, ""), "pilot stale");
  EXPECT_STREQ(kind_name(Kind::kQpInfeasible), "qp-infeasible");
  EXPECT_STREQ(kind_name(Kind::kNewPath), "new-path");
}

}  // namespace
}  // namespace conav::session
