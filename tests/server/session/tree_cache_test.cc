#include "server/session/tree_cache.h"

#include <gtest/gtest.h>

namespace conav::session {
namespace {

TEST(TreeCacheTest, TheKeyNamesWhatMakesATreeAndNothingElse) {
  const geometry::Pose2 goal{9, 5, 0};
  planning::PlannerParams p;
  const std::string k = TreeCache::key("default", goal, p);
  planning::PlannerParams later = p;
  later.max_time_s = p.max_time_s + 5;  // A time budget does not change a node-bounded tree.
  EXPECT_EQ(TreeCache::key("default", goal, later), k);
  planning::PlannerParams other = p;
  other.seed = p.seed + 1;
  EXPECT_NE(TreeCache::key("default", goal, other), k);
  other = p;
  other.steering.metric.k_phi += 0.1;
  EXPECT_NE(TreeCache::key("default", goal, other), k);
  EXPECT_NE(TreeCache::key("trap", goal, p), k);
  EXPECT_NE(TreeCache::key("default", {9, 5, 0.1}, p), k);
}

}  // namespace
}  // namespace conav::session
