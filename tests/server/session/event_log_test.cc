#include "server/session/event_log.h"

#include <gtest/gtest.h>

namespace conav::session {
namespace {

TEST(EventLogTest, DrainsInOrderAndEmpties) {
  EventLog log;
  log.push({SessionEvent::Kind::kReady});
  log.push({SessionEvent::Kind::kNewPath, 4});
  const auto events = log.drain();
  ASSERT_EQ(events.size(), 2u);
  EXPECT_EQ(events[0].kind, SessionEvent::Kind::kReady);
  EXPECT_EQ(events[1].path_id, 4u);
  EXPECT_TRUE(log.drain().empty());
}

TEST(EventLogTest, WhenFullTheOldestAreDropped) {
  EventLog log;
  for (planning::NodeId i = 0; i < EventLog::kCapacity + 5; ++i) {
    log.push({SessionEvent::Kind::kNewPath, i});
  }
  const auto events = log.drain();
  ASSERT_EQ(events.size(), EventLog::kCapacity);
  EXPECT_EQ(events.front().path_id, 5u);
  EXPECT_EQ(events.back().path_id, EventLog::kCapacity + 4);
}

}  // namespace
}  // namespace conav::session
