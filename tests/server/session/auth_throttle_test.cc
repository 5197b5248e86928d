#include "server/session/auth_throttle.h"

#include <gtest/gtest.h>

namespace conav::session {
namespace {

using std::chrono::milliseconds;
using std::chrono::seconds;

TEST(AuthThrottleTest, FreeFailuresThenDoublingDelaysUpToTheMax) {
  AuthThrottle t;
  const auto now = AuthThrottle::Clock::now();
  for (int i = 0; i < AuthThrottle::kFreeFailures; ++i)
    EXPECT_EQ(t.on_failure("a", now), milliseconds(0));
  EXPECT_EQ(t.on_failure("a", now), milliseconds(100));
  EXPECT_EQ(t.on_failure("a", now), milliseconds(200));
  EXPECT_EQ(t.on_failure("a", now), milliseconds(400));
  for (int i = 0; i < 20; ++i) t.on_failure("a", now);
  EXPECT_EQ(t.on_failure("a", now), AuthThrottle::kMaxDelay);
  EXPECT_EQ(t.on_failure("b", now), milliseconds(0)) << "another client is not slowed";
}

// Breaking it looks like: a client that holds any valid credential guesses at full speed
// (the old throttle cleared a client's record on every success, and there is no success
// call any more: the only way back to free answers is time).
TEST(AuthThrottleTest, OnlyTimeForgetsFailuresAtFiveAMinute) {
  AuthThrottle t;
  const auto t0 = AuthThrottle::Clock::now();
  for (int i = 0; i < 10; ++i) t.on_failure("c", t0);
  EXPECT_NEAR(t.failures("c", t0), 10.0, 1e-9);
  EXPECT_NEAR(t.failures("c", t0 + seconds(12)), 9.0, 1e-9) << "one failure leaks every 12 s";
  // A minute on, five have leaked: with this one six, so it is still answered late.
  const auto t1 = t0 + AuthThrottle::kWindow;
  EXPECT_EQ(t.on_failure("c", t1), milliseconds(100));
  // Six leak in 72 s: after that the count is gone, and a failure is free again.
  EXPECT_GT(t.failures("c", t1 + seconds(71)), 0.0);
  EXPECT_EQ(t.failures("c", t1 + seconds(73)), 0.0);
  EXPECT_EQ(t.on_failure("c", t1 + seconds(73)), milliseconds(0));
  // One failure every 12 s (five a minute) is never slowed, for as long as it goes on.
  const auto t2 = t0 + 10 * AuthThrottle::kWindow;
  for (int i = 0; i < 50; ++i) EXPECT_EQ(t.on_failure("d", t2 + i * seconds(12)), milliseconds(0));
}

TEST(AuthThrottleTest, ForgottenClientsAreDroppedWhenTheTableIsFull) {
  AuthThrottle t;
  const auto t0 = AuthThrottle::Clock::now();
  for (std::size_t i = 0; i < AuthThrottle::kMaxClients; ++i) t.on_failure(std::to_string(i), t0);
  EXPECT_EQ(t.tracked(), AuthThrottle::kMaxClients);
  t.on_failure("new", t0 + seconds(13));  // Every one-failure record has leaked to nothing.
  EXPECT_EQ(t.tracked(), 1u);
  for (std::size_t i = 0; i < AuthThrottle::kMaxClients; ++i) t.on_failure(std::to_string(i), t0);
  t.on_failure("newer", t0 + seconds(1));  // Full of live counts: the stalest goes.
  EXPECT_EQ(t.tracked(), AuthThrottle::kMaxClients);
  EXPECT_GT(t.failures("new", t0 + seconds(14)), 0.0) << "the newest record is kept";
}

TEST(AuthThrottleTest, TheClientIsThePeerOrWhatATrustedProxyForwards) {
  EXPECT_EQ(client_address("ipv4:10.1.2.3:5555", "", {}), "10.1.2.3");
  EXPECT_EQ(client_address("ipv6:[::1]:5555", "", {}), "::1");
  EXPECT_EQ(client_address("ipv4:10.1.2.3:5555", "6.6.6.6", {}), "10.1.2.3")
      << "an untrusted peer cannot choose its own name";
  EXPECT_EQ(client_address("ipv4:10.1.2.3:5555", "1.1.1.1, 7.7.7.7", {"10.1.2.3"}), "7.7.7.7")
      << "the last hop the trusted proxy saw";
  EXPECT_EQ(client_of("::1", "9.9.9.9", {"::1"}), "9.9.9.9") << "an HTTP peer's bare address";
}

}  // namespace
}  // namespace conav::session
