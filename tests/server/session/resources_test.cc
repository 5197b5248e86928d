// The server's resources are bounded: planner queue (fair between API keys), tree cache
// (LRU under a byte budget), plans nobody waits for, sessions per key; and RSS under churn.
#include <sched.h>
#include <sys/resource.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <fstream>
#include <future>
#include <thread>
#include <tuple>

#include <gtest/gtest.h>

#include "server/core/planning/plan_tree.h"
#include "server/session/service_error.h"
#include "server/session/session_manager.h"

namespace conav::session {
namespace {

using namespace std::chrono_literals;

TEST(PlannerPoolTest, OneKeysBurstDoesNotStarveAnothersSession) {
  PlannerPool pool(1, 1000);
  std::promise<void> release;
  std::shared_future<void> released = release.get_future().share();
  std::mutex mutex;
  std::vector<std::string> order;
  const auto task = [&](std::string name) {
    return [&, name] {
      const std::lock_guard lock(mutex);
      order.push_back(name);
    };
  };
  ASSERT_TRUE(pool.submit("a", [released] { released.wait(); }));  // Holds the only thread.
  while (pool.queued() != 0) std::this_thread::sleep_for(1ms);     // It has started.
  for (int i = 0; i < 200; ++i) ASSERT_TRUE(pool.submit("a", task("a")));
  ASSERT_TRUE(pool.submit("b", task("b")));
  release.set_value();
  while (pool.queued() != 0) std::this_thread::sleep_for(1ms);
  pool.stop();
  ASSERT_GE(order.size(), 2u);
  EXPECT_EQ(order.front(), "b") << "b's session is planned next, before a's 200";
}

/// The calling thread's scheduling policy, nice value and name, as the kernel has them.
struct ThreadLook {
  int policy = -1;
  int nice = 0;
  std::string name;
};
ThreadLook this_thread_look() {
  ThreadLook look;
  look.policy = sched_getscheduler(0);
  errno = 0;
  look.nice = getpriority(PRIO_PROCESS, static_cast<id_t>(gettid()));
  std::ifstream("/proc/thread-self/comm") >> look.name;
  return look;
}

TEST(PlannerPoolTest, ItsThreadsRunAtTheirPriorityUnderTheirName) {
  for (const auto& [priority, policy, nice] :
       {std::tuple{ThreadPriority::kIdle, SCHED_IDLE, 0},
        std::tuple{ThreadPriority::kBatch, SCHED_BATCH, 10},
        std::tuple{ThreadPriority::kNormal, SCHED_OTHER, 0}}) {
    PlannerPool pool(2, 10, priority);
    std::promise<ThreadLook> seen;
    ASSERT_TRUE(pool.submit("a", [&] { seen.set_value(this_thread_look()); }));
    const ThreadLook look = seen.get_future().get();
    EXPECT_EQ(look.policy, policy) << to_string(priority);
    EXPECT_EQ(look.nice, nice) << to_string(priority);
    EXPECT_EQ(look.name, "conav-planner");
  }
  // The test's own thread is untouched.
  EXPECT_EQ(sched_getscheduler(0), SCHED_OTHER);
  EXPECT_EQ(parse_thread_priority("idle"), ThreadPriority::kIdle);
  EXPECT_EQ(parse_thread_priority("Idle"), std::nullopt);
}

TEST(PlannerPoolTest, TheQueueIsBounded) {
  PlannerPool pool(1, 3);
  std::promise<void> release;
  std::shared_future<void> released = release.get_future().share();
  ASSERT_TRUE(pool.submit("a", [released] { released.wait(); }));
  while (pool.queued() != 0) std::this_thread::sleep_for(1ms);
  for (int i = 0; i < 3; ++i) EXPECT_TRUE(pool.submit("a", [] {}));
  EXPECT_FALSE(pool.submit("b", [] {})) << "full";
  release.set_value();
  pool.stop();
}

planning::PlannerParams small_tree(std::uint32_t seed) {
  planning::PlannerParams p;
  p.max_nodes = 400;
  p.seed = seed;
  return p;
}

/// Acquires the tree for `seed` and waits for it.
std::shared_ptr<const TreeOutcome> plan(TreeCache& cache, std::uint32_t seed) {
  const geometry::Scenario s = geometry::builtin_scenario("default");
  std::promise<std::shared_ptr<const TreeOutcome>> got;
  cache.acquire(TreeCache::key("default", s.goal, small_tree(seed)), s, small_tree(seed), "a",
                [&](std::shared_ptr<const TreeOutcome> o, bool) { got.set_value(o); });
  return got.get_future().get();
}

TEST(TreeCacheTest, ReadyTreesStayUnderTheBudgetAndTreesInUseAreKept) {
  planning::silence_planner_info_logs();
  PlannerPool pool(1);
  const auto first = plan(*std::make_unique<TreeCache>(pool, 1u << 30), 1);  // Its size.
  const std::size_t tree_bytes = first->tree->memory_bytes();
  TreeCache cache(pool, 3 * tree_bytes + tree_bytes / 2);            // Room for three.
  const std::shared_ptr<const TreeOutcome> held = plan(cache, 100);  // A session holds it.
  for (std::uint32_t seed = 1; seed <= 8; ++seed) {
    plan(cache, seed);
    EXPECT_LE(cache.usage().bytes, 3 * tree_bytes + tree_bytes / 2) << "after seed " << seed;
  }
  EXPECT_EQ(cache.usage().trees, 3u);
  // The held tree is still the cache's: asking again gives the very same one.
  EXPECT_EQ(plan(cache, 100), held);
  pool.stop();
}

TEST(TreeCacheTest, TreesSessionsLetGoOfAreDroppedByTrimOnceOverTheBudget) {
  planning::silence_planner_info_logs();
  PlannerPool pool(1);
  const auto first = plan(*std::make_unique<TreeCache>(pool, 1u << 30), 1);
  const std::size_t tree_bytes = first->tree->memory_bytes();
  TreeCache cache(pool, 2 * tree_bytes + tree_bytes / 2);  // Room for two.
  // Five sessions hold five trees: all are kept, over the budget (pinned).
  std::vector<std::shared_ptr<const TreeOutcome>> held;
  for (std::uint32_t seed = 1; seed <= 5; ++seed) held.push_back(plan(cache, seed));
  EXPECT_EQ(cache.usage().trees, 5u);
  EXPECT_EQ(cache.trim(), 0u);  // Nothing to drop while they are held.
  // They close; nothing else is planned, so only trim() can see it.
  held.erase(held.begin(), held.begin() + 4);
  const TreeCache::Usage before = cache.usage();
  EXPECT_EQ(before.trees, 5u);
  const std::size_t dropped = cache.trim();
  const TreeCache::Usage after = cache.usage();
  EXPECT_LE(after.bytes, 2 * tree_bytes + tree_bytes / 2);
  EXPECT_EQ(after.bytes, before.bytes - dropped);  // What it says it dropped, it dropped.
  EXPECT_LE(after.trees, 2u);               // At most the newest let-go one and the held one.
  EXPECT_EQ(plan(cache, 5), held.front());  // The held tree is still the cache's.
  EXPECT_EQ(cache.trim(), 0u);
  pool.stop();
}

TEST(TreeCacheTest, APlanNobodyWaitsForIsCancelled) {
  planning::silence_planner_info_logs();
  PlannerPool pool(1);
  TreeCache cache(pool, 1u << 30);
  const geometry::Scenario s = geometry::builtin_scenario("default");
  planning::PlannerParams big;
  big.max_nodes = 50'000;  // Seconds of work.
  const std::string key = TreeCache::key("default", s.goal, big);
  bool called = false;
  const auto ticket = cache.acquire(key, s, big, "a", [&](auto, bool) { called = true; });
  EXPECT_EQ(cache.usage().planning, 1u);
  cache.cancel_wait(key, ticket);
  const auto t0 = std::chrono::steady_clock::now();
  while (cache.usage().planning != 0 && std::chrono::steady_clock::now() - t0 < 20s) {
    std::this_thread::sleep_for(5ms);
  }
  EXPECT_EQ(cache.usage().planning, 0u) << "the plan stopped";
  EXPECT_EQ(cache.usage().trees, 0u) << "and nothing was kept";
  EXPECT_FALSE(called) << "nobody is told about a tree it gave up";
  pool.stop();
}

TEST(SessionManagerLimitsTest, EachApiKeyHasItsOwnSessionAllowance) {
  planning::silence_planner_info_logs();
  ServerParams p;
  p.planner = small_tree(1);
  p.max_sessions_per_key = 2;
  SteadyClock clock;
  SessionManager m(p, clock,
                   ApiKeys::parse("a operator aaaaaaaaaaaaaaaaaaaa\nb operator "
                                  "bbbbbbbbbbbbbbbbbbbb\n",
                                  "keys"));
  const geometry::Scenario s = geometry::builtin_scenario("default");
  const Caller a = m.caller("aaaaaaaaaaaaaaaaaaaa"), b = m.caller("bbbbbbbbbbbbbbbbbbbb");
  SessionRequest r{"default", s.start, s.goal, p.planner, p.guidance};
  m.create(r, a);
  m.create(r, a);  // The same tree: shared, no new plan.
  try {
    m.create(r, a);
    FAIL() << "a third session for a";
  } catch (const ServiceError& e) {
    EXPECT_EQ(e.code(), ErrorCode::kResourceExhausted);
  }
  EXPECT_NO_THROW(m.create(r, b)) << "b has its own allowance";
}

TEST(SessionManagerLimitsTest, AFullPlannerQueueIsRefusedAndClosingCancels) {
  planning::silence_planner_info_logs();
  ServerParams p;
  p.planner = small_tree(1);
  p.planner.max_nodes = 50'000;  // Seconds of work each.
  p.max_queued_plans = 1;
  SteadyClock clock;
  SessionManager m(p, clock);
  const geometry::Scenario s = geometry::builtin_scenario("default");
  const auto request = [&](std::uint32_t seed) {
    SessionRequest r{"default", s.start, s.goal, p.planner, p.guidance};
    r.planner.seed = seed;
    return r;
  };
  const auto running = m.create(request(5));
  while (m.usage().planning_queue != 0) std::this_thread::sleep_for(1ms);
  const auto queued = m.create(request(6));
  try {
    m.create(request(7));
    FAIL() << "a plan past the queue's bound";
  } catch (const ServiceError& e) {
    EXPECT_EQ(e.code(), ErrorCode::kResourceExhausted);
  }
  EXPECT_EQ(m.all().size(), 2u) << "the refused session is not kept";
  m.close({running.id, running.token, ""});
  m.close({queued.id, queued.token, ""});
  const auto t0 = std::chrono::steady_clock::now();
  while (m.usage().trees.planning != 0 && std::chrono::steady_clock::now() - t0 < 20s) {
    std::this_thread::sleep_for(5ms);
  }
  EXPECT_EQ(m.usage().trees.planning, 0u) << "closing the only waiters cancelled both plans";
}

long rss_kb() {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line)) {
    if (line.rfind("VmRSS:", 0) == 0) return std::stol(line.substr(6));
  }
  return -1;
}

// Not run under AddressSanitizer (tests/sanitize.sh leaves it out): its quarantine keeps freed
// memory, so RSS says nothing there.
TEST(SessionManagerLimitsTest, ChurnWithADistinctTreePerSessionStaysUnderTheCacheBudget) {
  planning::silence_planner_info_logs();
  ServerParams p;
  p.planner = small_tree(1);
  p.planner.max_nodes = 600;
  p.max_sessions = 20;
  p.tree_cache_mb = 8;
  SteadyClock clock;
  SessionManager m(p, clock);
  const geometry::Scenario s = geometry::builtin_scenario("default");
  const auto cycle = [&](std::uint32_t seed) {
    SessionRequest r{"default", s.start, s.goal, p.planner, p.guidance};
    r.planner.seed = seed;
    const auto c = m.create(r);
    while (c.session->info().state == SessionState::kPlanning) std::this_thread::sleep_for(1ms);
    m.close({c.id, c.token, ""});
  };
  for (std::uint32_t seed = 1; seed <= 20; ++seed) cycle(seed);  // Warm up the allocator.
  const long before = rss_kb();
  long peak = before;
  for (std::uint32_t seed = 21; seed <= 140; ++seed) {
    cycle(seed);
    peak = std::max(peak, rss_kb());
    ASSERT_LE(m.usage().trees.bytes, p.tree_cache_mb << 20);
  }
  const double growth_mb = static_cast<double>(peak - before) / 1024.0;
  std::printf("RSS %.1f MB before, peak %.1f MB over 120 sessions on distinct trees (%zu kept)\n",
              before / 1024.0, peak / 1024.0, m.usage().trees.trees);
  // Without the budget: 120 trees of about 0.55 MB each, some 66 MB.
  EXPECT_LT(growth_mb, static_cast<double>(p.tree_cache_mb) + 8.0);
}

}  // namespace
}  // namespace conav::session
