// The leases on the manual clock: every turn is called here at a time the test chooses, and
// the store's leases run on the same clock, so "before it runs out" is checked exactly.
#include "server/session/lease_keeper.h"

#include <gtest/gtest.h>

#include "server/session/service_error.h"
#include "tests/server/session/memory_store.h"

namespace conav::session {
namespace {

using namespace std::chrono_literals;

struct Fixture {
  Fixture() {
    store.set_shared(true);
    store.use_clock(&clock);
  }
  ManualClock clock;
  MemoryStore store;
  std::vector<std::string> lost, handed;  // a's, by LeaseKeeper::Loss.
  LeaseKeeper a{store, "a", 0.3, clock, [this](const std::string& id, LeaseKeeper::Loss why) {
                  (why == LeaseKeeper::Loss::kLost ? lost : handed).push_back(id);
                }};
  LeaseKeeper b{store, "b", 0.3, clock, [](const std::string&, LeaseKeeper::Loss) {}};
  void step(std::chrono::milliseconds d) {
    clock.advance(d);
    a.turn(clock.now());
  }
};

TEST(LeaseKeeperTest, OneReplicaAtATimeAndRenewedWhileItServes) {
  Fixture f;
  EXPECT_EQ(f.a.claim("s1"), LeaseKeeper::Claim::kTaken);
  EXPECT_EQ(f.a.claim("s1"), LeaseKeeper::Claim::kAlreadyHeld) << "a second stream";
  for (int i = 0; i < 30; ++i) f.step(100ms);  // Three seconds, ten leases long.
  EXPECT_TRUE(f.lost.empty()) << "renewed every turn";
  EXPECT_EQ(f.store.lease_holder("s1"), "a");
  try {
    f.b.claim("s1");
    ADD_FAILURE() << "b took a lease a holds";
  } catch (const ServiceError& e) {
    EXPECT_EQ(e.code(), ErrorCode::kUnavailable);
    EXPECT_NE(std::string(e.what()).find("replica 'a'"), std::string::npos) << e.what();
  }
  EXPECT_EQ(f.store.lease_holder("s1"), "a") << "refused, b only asked for it";
}

// Breaking it looks like: a session whose pilot stream reached one replica and robot stream
// another stays split for as long as the first stream lasts, the robot refused every time it
// asks (what the chaos run found after all replicas restarted at once).
TEST(LeaseKeeperTest, ALeaseAnotherReplicaAskedForIsHandedOverOnceHeldALease) {
  Fixture f;
  std::shared_ptr<const LeaseDeadline> d;
  ASSERT_EQ(f.a.claim("s1", &d), LeaseKeeper::Claim::kTaken);  // Taken at t = 0.
  f.step(100ms);
  EXPECT_THROW(f.b.claim("s1"), ServiceError) << "refused, and asks for it";
  f.step(100ms);  // 200 ms: held here less than a lease (0.3 s).
  EXPECT_TRUE(f.handed.empty()) << "not handed back and forth faster than once a lease";
  EXPECT_TRUE(f.a.holds("s1"));
  EXPECT_EQ(f.store.lease_holder("s1"), "a");
  f.step(100ms);  // 300 ms.
  EXPECT_EQ(f.handed, std::vector<std::string>{"s1"});
  EXPECT_TRUE(f.lost.empty()) << "handed over, not lost";
  EXPECT_FALSE(f.a.holds("s1"));
  EXPECT_FALSE(d->holds_at(f.clock.now())) << "no more driving here";
  EXPECT_EQ(f.store.lease_holder("s1"), "") << "given up in the store, not left to run out";
  EXPECT_EQ(f.b.claim("s1"), LeaseKeeper::Claim::kTaken) << "at once";
  const LeaseKeeper::Stats a = f.a.stats(), b = f.b.stats();  // What conav_leases shows.
  EXPECT_EQ(a.held, 0u);
  EXPECT_EQ(a.taken, 1u);
  EXPECT_EQ(a.handed_over, 1u);
  EXPECT_EQ(a.lost, 0u);
  EXPECT_EQ(b.held, 1u);
  EXPECT_EQ(b.refused, 1u);
  EXPECT_EQ(b.taken, 1u);
  // b holds it now: a's old want is gone with a's lease, so b keeps it.
  for (int i = 0; i < 10; ++i) {
    f.clock.advance(100ms);
    f.b.turn(f.clock.now());
  }
  EXPECT_EQ(f.store.lease_holder("s1"), "b");
}

TEST(LeaseKeeperTest, AReplicaThatCannotRenewGivesUpBeforeItsLeaseRunsOut) {
  Fixture f;
  ASSERT_EQ(f.a.claim("s1"), LeaseKeeper::Claim::kTaken);
  f.step(100ms);  // Renewed at t = 100 ms: the store's lease runs to 400 ms.
  f.store.set_failing(true);
  f.step(100ms);  // 200 ms: the next turn (300 ms) is still before 400 ms.
  EXPECT_TRUE(f.lost.empty());
  f.store.set_failing(false);
  EXPECT_EQ(f.store.lease_holder("s1"), "a");
  f.store.set_failing(true);
  f.step(100ms);  // 300 ms: the next turn (400 ms) would be too late.
  ASSERT_EQ(f.lost, std::vector<std::string>{"s1"});
  f.store.set_failing(false);
  EXPECT_EQ(f.store.lease_holder("s1"), "a") << "given up while the store still had it";
  EXPECT_FALSE(f.a.holds("s1"));
  EXPECT_THROW(f.b.claim("s1"), ServiceError) << "and nobody else may take it yet";
  f.clock.advance(101ms);
  EXPECT_EQ(f.b.claim("s1"), LeaseKeeper::Claim::kTaken) << "once it ran out";
}

// Breaking it looks like: a renewal that hangs (a cut link to the store) and then fails,
// judged by the time its turn began: the replica drives on a lease that ran out while it
// waited, which another replica may have taken meanwhile.
TEST(LeaseKeeperTest, ARenewalThatHangsThenFailsIsJudgedByTheTimeItEnded) {
  Fixture f;
  ASSERT_EQ(f.a.claim("s1"), LeaseKeeper::Claim::kTaken);
  f.step(100ms);  // Renewed at t = 100 ms: the store's lease runs to 400 ms.
  f.store.set_failing(true);
  f.store.before_renew([&] { f.clock.advance(3s); });  // The call takes 3 s, then fails.
  f.step(100ms);  // The turn begins at 200 ms (its next, 300 ms, in time) and ends at 3.2 s.
  ASSERT_EQ(f.lost, std::vector<std::string>{"s1"});
  EXPECT_FALSE(f.a.holds("s1"));
  EXPECT_EQ(f.a.stats().lost, 1u);
  EXPECT_EQ(f.a.stats().handed_over, 0u);
}

// Breaking it looks like: the drive stream goes on driving on a lease the keeper no longer
// renews (or gave up), because nothing but the keeper's own turns knew when it ran out.
TEST(LeaseKeeperTest, TheDeadlineMovesWithEachRenewalAndLapsesWhenTheLeaseIsLost) {
  Fixture f;
  std::shared_ptr<const LeaseDeadline> d;
  ASSERT_EQ(f.a.claim("s1", &d), LeaseKeeper::Claim::kTaken);
  ASSERT_TRUE(d);
  const TimePoint t0 = f.clock.now();
  EXPECT_TRUE(d->holds_at(t0 + 299ms));
  EXPECT_FALSE(d->holds_at(t0 + 300ms)) << "taken at t0 for 300 ms";
  f.step(100ms);
  EXPECT_TRUE(d->holds_at(t0 + 399ms)) << "renewed at 100 ms";
  EXPECT_FALSE(d->holds_at(t0 + 400ms));
  std::shared_ptr<const LeaseDeadline> second;
  ASSERT_EQ(f.a.claim("s1", &second), LeaseKeeper::Claim::kAlreadyHeld);
  EXPECT_EQ(second, d) << "one deadline for every stream of the session";
  f.store.set_failing(true);
  f.step(100ms);
  f.step(100ms);  // 300 ms: given up (its next turn would be too late).
  ASSERT_EQ(f.lost, std::vector<std::string>{"s1"});
  EXPECT_FALSE(d->holds_at(f.clock.now())) << "lapsed at once, not at 400 ms";
}

// A renewal counts from when it was sent: one whose answer took 3 s may have been applied at
// once, and run out in the store long before the answer came (another replica could be
// driving by then), so the drive waits for the next renewal.
TEST(LeaseKeeperTest, ARenewalThatHangsThenSucceedsCountsFromWhenItWasSent) {
  Fixture f;
  std::shared_ptr<const LeaseDeadline> d;
  ASSERT_EQ(f.a.claim("s1", &d), LeaseKeeper::Claim::kTaken);
  f.store.before_renew([&] { f.clock.advance(3s); });
  f.step(100ms);  // Sent at 100 ms, back at 3.1 s.
  EXPECT_TRUE(f.lost.empty()) << "the store renewed it";
  EXPECT_FALSE(d->holds_at(f.clock.now()));
  f.store.before_renew(nullptr);
  f.step(100ms);
  EXPECT_TRUE(d->holds_at(f.clock.now() + 299ms)) << "renewed again in time";
}

TEST(LeaseKeeperTest, ALeaseOutlivesItsLastStreamByATurnThenGoes) {
  Fixture f;
  ASSERT_EQ(f.a.claim("s1"), LeaseKeeper::Claim::kTaken);
  f.a.release("s1");
  f.step(50ms);
  EXPECT_TRUE(f.a.holds("s1")) << "kept for a robot that reconnects at once";
  EXPECT_EQ(f.a.claim("s1"), LeaseKeeper::Claim::kTaken) << "which finds it here";
  std::shared_ptr<const LeaseDeadline> d;
  ASSERT_EQ(f.a.claim("s1", &d), LeaseKeeper::Claim::kAlreadyHeld);
  f.a.release("s1");
  f.a.release("s1");
  f.step(100ms);
  f.step(100ms);
  EXPECT_FALSE(f.a.holds("s1"));
  EXPECT_FALSE(d->holds_at(f.clock.now())) << "a lease given up holds no longer";
  EXPECT_EQ(f.store.lease_holder("s1"), "") << "given up in the store too";
  EXPECT_EQ(f.b.claim("s1"), LeaseKeeper::Claim::kTaken);
  EXPECT_TRUE(f.lost.empty()) << "a release is not a loss";
}

TEST(LeaseKeeperTest, AnAbandonedClaimAndAFailingStoreAreUnavailable) {
  Fixture f;
  ASSERT_EQ(f.a.claim("s1"), LeaseKeeper::Claim::kTaken);
  f.a.abandon("s1");
  EXPECT_FALSE(f.a.holds("s1"));
  EXPECT_EQ(f.b.claim("s1"), LeaseKeeper::Claim::kTaken);
  f.store.set_failing(true);
  try {
    f.a.claim("s2");
    ADD_FAILURE() << "a lease taken from a failing store";
  } catch (const ServiceError& e) {
    EXPECT_EQ(e.code(), ErrorCode::kUnavailable);
  }
}

}  // namespace
}  // namespace conav::session
