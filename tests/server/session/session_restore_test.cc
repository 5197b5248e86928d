// A server's sessions through a store into another server: the same ids, credentials, tree,
// path, state and robot pose; the robot held until the regrown tree is there.
#include <atomic>
#include <chrono>
#include <thread>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "server/core/planning/plan_tree.h"
#include "server/session/service_error.h"
#include "server/session/session_manager.h"
#include "tests/server/session/memory_store.h"

namespace conav::session {
namespace {

using ::testing::HasSubstr;
using namespace std::chrono_literals;

ServerParams small() {
  planning::silence_planner_info_logs();
  ServerParams p;
  p.planner.max_nodes = 400;
  p.max_tree_nodes = 1000;
  return p;
}

SessionRequest request(const ServerParams& p) {
  const geometry::Scenario s = geometry::builtin_scenario("default");
  return {"default", s.start, s.goal, p.planner, p.guidance};
}

bool wait_for(const std::function<bool()>& done) {
  const auto deadline = std::chrono::steady_clock::now() + 20s;
  while (!done()) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(5ms);
  }
  return true;
}

TEST(SessionRestoreTest, ASessionComesBackWithItsCredentialsTreePathAndPose) {
  const ServerParams p = small();
  SteadyClock clock;
  MemoryStore store;
  SessionManager::Created made;
  SessionInfo before;
  {
    SessionManager first(p, clock);
    first.use_store(store, nullptr, 1h);
    made = first.create(request(p));
    ASSERT_TRUE(wait_for([&] { return made.session->info().state == SessionState::kReady; }));
    // Somewhere along the way, with a dynamic obstacle.
    const geometry::Pose2 pose{2.0, 4.0, 0.3};
    made.session->drive({pose, 0.4, 0.1});
    PilotInput command;
    command.speed_mps = 0.3;
    made.session->guide(command);
    made.session->set_obstacles({{5, {{6.0, 6.0}, 0.25, {0.0, 0.1}}}});
    before = made.session->info();
    ASSERT_TRUE(first.flush_store());
    // The server dies here: nothing more is written (no shutdown()).
  }
  SessionManager second(p, clock);
  const SessionManager::Restored r = second.use_store(store, nullptr, 1h);
  EXPECT_EQ(r.sessions, 1u);
  EXPECT_TRUE(r.skipped.empty());
  const std::shared_ptr<Session> s = second.authorize({made.id, made.token, ""}, Need::kDrive);
  EXPECT_EQ(second.authorize({made.id, made.watch_token, ""}, Need::kWatch), s);
  EXPECT_EQ(s->access("not the token"), Session::Access::kNone);

  // Until the tree is regrown the robot is held, whatever the pilot says.
  ASSERT_TRUE(wait_for([&] { return s->info().state == SessionState::kReady; }));
  const SessionInfo after = s->info();
  EXPECT_EQ(after.tree_nodes, before.tree_nodes) << "the same tree, regrown";
  EXPECT_EQ(after.path_id, before.path_id) << "the same path";
  EXPECT_EQ(after.robot_pose.x, before.robot_pose.x);
  EXPECT_EQ(after.robot_pose.theta, before.robot_pose.theta);
  EXPECT_EQ(after.goal.x, before.goal.x);
  EXPECT_EQ(s->snapshot().obstacles.size(), 1u);
  const auto tree_a = made.session->tree(), tree_b = s->tree();
  ASSERT_TRUE(tree_a && tree_b);
  ASSERT_EQ(tree_a->tree().size(), tree_b->tree().size());
  for (planning::NodeId n = 0; n < tree_a->tree().size(); n += 37) {
    EXPECT_EQ(tree_a->tree().node(n).pose.x, tree_b->tree().node(n).pose.x) << n;
    EXPECT_EQ(tree_a->tree().node(n).parent, tree_b->tree().node(n).parent) << n;
  }
}

TEST(SessionRestoreTest, TheRobotIsHeldUntilTheRegrownTreeIsThere) {
  ServerParams p = small();
  p.planner.max_nodes = 1000;  // Long enough to catch it planning.
  SteadyClock clock;
  MemoryStore store;
  SessionManager::Created made;
  {
    SessionManager first(p, clock);
    first.use_store(store, nullptr, 1h);
    made = first.create(request(p));
    ASSERT_TRUE(wait_for([&] { return made.session->info().state == SessionState::kReady; }));
    ASSERT_TRUE(first.flush_store());
  }
  SessionManager second(p, clock);
  second.use_store(store, nullptr, 1h);
  const std::shared_ptr<Session> s = second.find(made.id);
  PilotInput command;
  command.speed_mps = 0.5;
  EXPECT_EQ(s->info().state, SessionState::kPlanning) << "regrowing, whatever it was";
  const PilotResult answer = s->guide(command);
  const DriveResult held = s->drive({geometry::builtin_scenario("default").start, 0.0, 0.0});
  // A 1,000-node tree takes tens of milliseconds on the pool: this ran before it came.
  ASSERT_FALSE(s->has_tree());
  EXPECT_TRUE(answer.planning);
  EXPECT_TRUE(held.held);
  EXPECT_EQ(held.speed_mps, 0.0);
  ASSERT_TRUE(wait_for([&] { return s->info().state == SessionState::kReady; }));
  s->guide(command);
  const DriveResult live = s->drive({geometry::builtin_scenario("default").start, 0.0, 0.0});
  EXPECT_FALSE(live.held);
  EXPECT_FALSE(live.pilot_stale);
  EXPECT_EQ(live.speed_mps, 0.5);
}

TEST(SessionRestoreTest, ClosedAndIdleSessionsAreDeletedNotRestored) {
  ServerParams p = small();
  p.session_idle_ttl_s = 60.0;
  SteadyClock clock;
  MemoryStore store;
  std::string kept, closed;
  {
    SessionManager first(p, clock);
    first.use_store(store, nullptr, 1h);
    const SessionManager::Created a = first.create(request(p));
    const SessionManager::Created b = first.create(request(p));
    kept = a.id;
    closed = b.id;
    first.close({b.id, b.token, ""});
    ASSERT_TRUE(first.flush_store());
    EXPECT_EQ(store.session_count(), 1u);
  }
  // One more, idle for two minutes already (as if the server had been down that long).
  SessionRecord old = *store.load_session(kept);
  old.id = "s-old";
  old.idle_since_unix_s -= 120.0;
  store.apply({{old}, {}, {}, {}});
  store.put_raw("s-garbled", "{not json");
  SessionManager second(p, clock);
  const SessionManager::Restored r = second.use_store(store, nullptr, 1h);
  EXPECT_EQ(r.sessions, 1u);
  EXPECT_EQ(r.expired, 1u);
  ASSERT_EQ(r.skipped.size(), 1u);
  EXPECT_THAT(r.skipped[0], HasSubstr("s-garbled"));
  EXPECT_NO_THROW(second.find(kept));
  EXPECT_THROW(second.find(closed), ServiceError);
  EXPECT_THROW(second.find("s-old"), ServiceError);
  EXPECT_FALSE(store.load_session("s-old")) << "expired: deleted from the store";
  EXPECT_EQ(store.session_count(), 2u) << "the unreadable record is kept for a newer server";
}

TEST(SessionRestoreTest, AShutdownKeepsTheSessionsAnExpiryDeletesThem) {
  ServerParams p = small();
  p.session_idle_ttl_s = 60.0;
  ManualClock clock;
  MemoryStore store;
  std::string id;
  {
    SessionManager first(p, clock);
    first.use_store(store, nullptr, 1h);
    id = first.create(request(p)).id;
    first.shutdown();  // SIGTERM: an upgrade. The session stays for the next server.
  }
  ASSERT_TRUE(store.load_session(id));
  SessionManager second(p, clock);
  EXPECT_EQ(second.use_store(store, nullptr, 1h).sessions, 1u);
  clock.advance(std::chrono::seconds(30));
  EXPECT_TRUE(second.expire_idle().empty());
  clock.advance(std::chrono::seconds(31));
  EXPECT_EQ(second.expire_idle().size(), 1u) << "idle 61 s, past its 60 s";
  ASSERT_TRUE(second.flush_store());
  EXPECT_FALSE(store.load_session(id)) << "expired: deleted from the store";
}

TEST(SessionRestoreTest, UploadedMapsOutliveTheServer) {
  const ServerParams p = small();
  SteadyClock clock;
  MemoryStore store;
  std::string id;
  const Caller ops{"ops", Role::kOperator};
  {
    SessionManager first(p, clock);
    first.use_store(store, nullptr, 1h);
    id = first.maps().upload(geometry::builtin_scenario("trap").map, "my trap", ops);
    const std::string gone = first.maps().upload(geometry::builtin_scenario("trap").map, "x", ops);
    first.maps().remove(gone, ops);
    ASSERT_TRUE(first.flush_store());
  }
  SessionManager second(p, clock);
  EXPECT_EQ(second.use_store(store, nullptr, 1h).maps, 1u);
  EXPECT_EQ(second.maps().get(id, ops).obstacles.size(),
            geometry::builtin_scenario("trap").map.obstacles.size());
  EXPECT_THROW(second.maps().get(id, {"other", Role::kOperator}), ServiceError)
      << "still its owner's";
  EXPECT_EQ(second.maps().uploaded(), 1u);
}

}  // namespace
}  // namespace conav::session

namespace conav::session {
namespace {

/// Two replicas on one shared store, on the manual clock (the store's leases too): a lease
/// runs out only when the test moves the clock, however busy the machine is.
struct Replicas {
  explicit Replicas(double lease_s) {
    store.set_shared(true);
    store.use_clock(&clock);
    ServerParams p = small();
    p.lease_s = lease_s;
    p.replica_name = "a";
    a = std::make_unique<SessionManager>(p, clock);
    p.replica_name = "b";
    b = std::make_unique<SessionManager>(p, clock);
    a->use_store(store, nullptr, 10ms);
    b->use_store(store, nullptr, 10ms);
  }
  ManualClock clock;
  MemoryStore store;
  std::unique_ptr<SessionManager> a, b;
};

ErrorCode error_code(const std::function<void()>& f) {
  try {
    f();
  } catch (const ServiceError& e) {
    return e.code();
  }
  ADD_FAILURE() << "no error";
  return ErrorCode::kInvalidArgument;
}

TEST(SessionLeaseTest, AnyReplicaLoadsASessionOneAtATimeDrivesIt) {
  Replicas r(0.3);
  const SessionManager::Created made = r.a->create(request(small()));
  ASSERT_TRUE(r.store.load_session(made.id)) << "in the store before the client hears of it";
  const std::shared_ptr<Session> at_b = r.b->authorize({made.id, made.token, ""}, Need::kDrive);
  EXPECT_EQ(at_b->id(), made.id) << "b loaded it from the store";

  const std::shared_ptr<Session> driving = r.a->claim(made.session);
  EXPECT_EQ(r.store.lease_holder(made.id), "a");
  EXPECT_EQ(error_code([&] { r.b->claim(at_b); }), ErrorCode::kUnavailable);
  EXPECT_EQ(r.a->claim(driving), driving) << "a second stream of the holder";
  ASSERT_TRUE(wait_for([&] { return driving->info().state == SessionState::kReady; }));
  driving->drive({{2.5, 4.5, 0.2}, 0.0, 0.0});
  r.a->release(*driving);
  r.a->release(*driving);  // Both streams gone: given up at a turn a turn's time later.
  r.clock.advance(200ms);
  std::shared_ptr<Session> now_b;
  ASSERT_TRUE(wait_for([&] {
    try {
      now_b = r.b->claim(r.b->find(made.id));
      return true;
    } catch (const ServiceError&) {
      return false;
    }
  }));
  EXPECT_EQ(r.store.lease_holder(made.id), "b");
  EXPECT_NE(now_b, at_b) << "a drove it since b's copy: b took up the newest record";
  EXPECT_TRUE(at_b->handed_over());
  EXPECT_EQ(now_b->info().robot_pose.x, 2.5);
  // Every replica lists it; the one serving it shows it live.
  EXPECT_EQ(r.a->list_info(kOpenCaller).size(), 1u);
  EXPECT_EQ(r.b->list_info(kOpenCaller).size(), 1u);
}

// When (before the lease runs out) is lease_keeper_test.cc's, on the manual clock; here, what
// the manager does then.
TEST(SessionLeaseTest, AReplicaThatCannotRenewHandsItsSessionOverAndTheStoreKeepsIt) {
  Replicas r(0.3);
  const SessionManager::Created made = r.a->create(request(small()));
  const std::shared_ptr<Session> s = r.a->claim(made.session);
  EXPECT_FALSE(s->handed_over());
  r.store.set_failing(true);
  r.clock.advance(300ms);  // The next turn finds its last renewal a lease old.
  ASSERT_TRUE(wait_for([&] { return s->handed_over(); }));
  EXPECT_TRUE(s->closed()) << "its streams end with the session";
  r.store.set_failing(false);
  EXPECT_TRUE(r.store.load_session(made.id)) << "and the store keeps it for the next replica";
}

// Breaking it looks like: the robot driven on while the keeper's renewal hangs (a cut link
// to PostgreSQL holds the call for as long as the cut lasts), past the moment another
// replica may take the session: two replicas driving one robot.
TEST(SessionLeaseTest, WhileARenewalHangsTheRobotStopsWhenTheLeaseRunsOutAndGoesOnAfter) {
  Replicas r(0.3);
  const SessionManager::Created made = r.a->create(request(small()));
  const std::shared_ptr<Session> s = r.a->claim(made.session);
  ASSERT_TRUE(wait_for([&] { return s->info().state == SessionState::kReady; }));
  std::atomic<bool> hanging{false}, let_go{false};
  r.store.before_renew([&] {
    hanging = true;
    while (!let_go) std::this_thread::sleep_for(1ms);
  });
  struct LetGo {  // Whatever fails below, the keeper's thread must not hang for ever.
    std::atomic<bool>& flag;
    ~LetGo() { flag = true; }
  } let_go_at_end{let_go};
  ASSERT_TRUE(wait_for([&] { return hanging.load(); }));
  // The clock has not moved since the claim: every renewal so far, and the one hanging, was
  // sent at its time, so the lease holds for 300 ms from now.
  const geometry::Pose2 pose = geometry::builtin_scenario("default").start;
  PilotInput command;
  command.speed_mps = 0.5;
  const auto drive_now = [&] {
    s->guide(command);  // A fresh command each time: the pilot is never stale here.
    return s->drive({pose, 0.0, 0.0});
  };
  r.clock.advance(299ms);
  const DriveResult before = drive_now();
  EXPECT_FALSE(before.held);
  EXPECT_EQ(before.speed_mps, 0.5) << "driven while the lease holds";
  r.clock.advance(1ms);
  const DriveResult after = drive_now();
  EXPECT_TRUE(after.held) << "the lease ran out while its renewal hung";
  EXPECT_EQ(after.speed_mps, 0.0);
  EXPECT_EQ(after.yaw_rate_radps, 0.0);
  let_go = true;  // The store answers: the next renewal holds again, and so does the drive.
  ASSERT_TRUE(wait_for([&] { return !drive_now().held; }));
  EXPECT_EQ(drive_now().speed_mps, 0.5);
  EXPECT_FALSE(s->handed_over()) << "nobody else took it";
}

// Breaking it looks like: the second stream attached to the old copy, refused with
// FAILED_PRECONDITION ("closed"), so a station reconnecting beside its robot after a failover
// waited out another backoff (the failover test's 3.2 s gap).
TEST(SessionLeaseTest, ASecondStreamOfATakenOverSessionGetsTheNewCopy) {
  Replicas r(0.3);
  const SessionManager::Created made = r.a->create(request(small()));
  const std::shared_ptr<Session> at_b = r.b->find(made.id);  // b's copy, made now.
  const std::shared_ptr<Session> driving = r.a->claim(made.session);
  ASSERT_TRUE(wait_for([&] { return driving->info().state == SessionState::kReady; }));
  driving->drive({{2.5, 4.5, 0.2}, 0.0, 0.0});
  ASSERT_TRUE(r.a->flush_store());  // a wrote it after b's copy was made.
  r.a->release(*driving);
  r.clock.advance(200ms);
  std::shared_ptr<Session> first;  // The robot's stream at b, say.
  ASSERT_TRUE(wait_for([&] {
    try {
      first = r.b->claim(at_b);
      return true;
    } catch (const ServiceError&) {
      return false;
    }
  }));
  EXPECT_NE(first, at_b) << "b took up a's newer record";
  EXPECT_EQ(r.b->claim(at_b), first) << "the station's stream, which found the old copy";
}

// Breaking it looks like: b's last flush writing its unleased copy over a's record
// (written_by "b"). ThreadSanitizer found the order that allowed it: the manager dropped its
// leases before its writer's last flush, which then took every session as its own.
TEST(SessionLeaseTest, AReplicaGoingAwayWritesNothingItDoesNotLease) {
  Replicas r(0.3);
  const SessionManager::Created made = r.a->create(request(small()));
  ASSERT_TRUE(r.a->flush_store());
  ASSERT_EQ(r.store.load_session(made.id)->written_by, "a");
  r.b->find(made.id);  // b's copy, from the store; b holds no lease on it.
  r.b.reset();         // b's destructor: its writer's last flush.
  EXPECT_EQ(r.store.load_session(made.id)->written_by, "a");
}

TEST(SessionLeaseTest, ASessionClosedByAnotherReplicaIsNotFoundAtClaim) {
  Replicas r(0.3);
  const SessionManager::Created made = r.a->create(request(small()));
  const std::shared_ptr<Session> at_b = r.b->find(made.id);
  r.a->close({made.id, made.token, ""});
  ASSERT_TRUE(r.a->flush_store());
  EXPECT_EQ(error_code([&] { r.b->claim(at_b); }), ErrorCode::kNotFound);
  EXPECT_EQ(error_code([&] { r.b->find(made.id); }), ErrorCode::kNotFound);
}

}  // namespace
}  // namespace conav::session
