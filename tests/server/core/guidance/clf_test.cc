#include "server/core/guidance/clf.h"

#include <gtest/gtest.h>

namespace conav::guidance {
namespace {

TEST(ClfTest, IsTheClosedFormMinNormControl) {
  const Eigen::Vector2d x(1, 1), tg(2, 3);
  const Eigen::Vector2d u = clf_control(x, tg, 1.6, 100.0);
  EXPECT_TRUE(u.isApprox(0.8 * (tg - x)));
  // It meets the CLF condition of eq. (6) with equality: 2 (x - x_tg) . u + p V = 0.
  EXPECT_NEAR(2.0 * (x - tg).dot(u) + 1.6 * (x - tg).squaredNorm(), 0.0, 1e-12);
}

TEST(ClfTest, SaturatesAtTheSpeedLimitKeepingTheDirection) {
  const Eigen::Vector2d u = clf_control({0, 0}, {10, 0}, 1.6, 0.5);
  EXPECT_NEAR(u.norm(), 0.5, 1e-12);
  EXPECT_NEAR(u.y(), 0.0, 1e-12);
  EXPECT_GT(u.x(), 0.0);
  EXPECT_EQ(clf_control({2, 2}, {2, 2}, 1.6, 0.5), Eigen::Vector2d::Zero());
}

}  // namespace
}  // namespace conav::guidance
