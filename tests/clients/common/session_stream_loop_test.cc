#include "clients/common/session_stream_loop.h"

#include <gtest/gtest.h>

#include "clients/common/percentiles.h"

namespace conav::clients {
namespace {

using std::chrono::milliseconds;

TEST(BackoffTest, DoublesWhileNothingStreamsAndResetsOnceSomethingDid) {
  Backoff b;
  EXPECT_EQ(b.next(false), milliseconds(100));
  EXPECT_EQ(b.next(false), milliseconds(200));
  EXPECT_EQ(b.next(false), milliseconds(400));
  EXPECT_EQ(b.next(false), milliseconds(800));
  EXPECT_EQ(b.next(false), milliseconds(1600));
  EXPECT_EQ(b.next(false), Backoff::kMax);
  EXPECT_EQ(b.next(false), Backoff::kMax);
  EXPECT_EQ(b.next(true), Backoff::kFirst);  // A stream that carried messages: back at once.
  EXPECT_EQ(b.next(false), milliseconds(200));
}

// Breaking it looks like: a failover's robot asking again at 100, 300, 700, 1,500 ms after
// the kill while the lease ran out at 700 ms (the failover test's 1.6 s gap).
TEST(BackoffTest, ARefusalThatSaysWhenToAskAgainIsAskedAgainJustAfterIt) {
  Backoff b;
  EXPECT_EQ(b.next(true, milliseconds(640)), milliseconds(640) + Backoff::kAfterRetryAfter);
  EXPECT_EQ(b.next(false, milliseconds(0)), Backoff::kAfterRetryAfter) << "sooner than backoff";
  EXPECT_EQ(b.next(false, milliseconds(60'000)), Backoff::kMax) << "never past the longest wait";
  EXPECT_EQ(b.next(false), milliseconds(800)) << "the schedule went on meanwhile";
}

TEST(PercentilesTest, NearestRankAndMedian) {
  std::vector<double> s;
  for (int i = 1; i <= 1000; ++i) s.push_back(i);
  const Percentiles p = percentiles(s);
  EXPECT_EQ(p.p50, 501);
  EXPECT_EQ(p.p99, 991);
  EXPECT_EQ(p.p999, 1000);
  EXPECT_EQ(p.max, 1000);
  EXPECT_EQ(p.count, 1000u);
  EXPECT_EQ(percentiles({}).count, 0u);
  EXPECT_EQ(median({3, 1, 2}), 2);
  EXPECT_EQ(median({4, 1, 3, 2}), 2.5);
  EXPECT_EQ(median({}), 0);
  EXPECT_EQ(latency_summary(std::vector<double>{}), "no samples");
  EXPECT_EQ(latency_summary({10, 20, 30}), "p50 20 us, p99 30 us (3 samples)");
}

}  // namespace
}  // namespace conav::clients
