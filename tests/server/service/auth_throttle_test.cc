#include "server/service/auth_throttle.h"

#include <gtest/gtest.h>

namespace conav::service {
namespace {

using std::chrono::milliseconds;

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
  t.on_success("a");
  EXPECT_EQ(t.on_failure("a", now), milliseconds(0)) << "a success clears the record";
  for (int i = 0; i < 10; ++i) t.on_failure("c", now);
  EXPECT_EQ(t.on_failure("c", now + AuthThrottle::kWindow + milliseconds(1)), milliseconds(0))
      << "a record older than the window is forgotten";
}

TEST(AuthThrottleTest, TheClientIsThePeerOrWhatATrustedProxyForwards) {
  EXPECT_EQ(client_address("ipv4:10.1.2.3:5555", "", {}), "10.1.2.3");
  EXPECT_EQ(client_address("ipv6:[::1]:5555", "", {}), "::1");
  EXPECT_EQ(client_address("ipv4:10.1.2.3:5555", "6.6.6.6", {}), "10.1.2.3")
      << "an untrusted peer cannot choose its own name";
  EXPECT_EQ(client_address("ipv4:10.1.2.3:5555", "1.1.1.1, 7.7.7.7", {"10.1.2.3"}), "7.7.7.7")
      << "the last hop the trusted proxy saw";
}

}  // namespace
}  // namespace conav::service
