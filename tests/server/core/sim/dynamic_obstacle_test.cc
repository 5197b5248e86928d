#include "server/core/sim/dynamic_obstacle.h"

#include <cmath>

#include <gtest/gtest.h>

namespace conav::sim {
namespace {

TEST(DynamicObstacleTest, IntegratesVdynSinPsiT) {
  const DynamicObstacle o{{1, 2}, {0.5, 0}, 0.4, 0.3};
  EXPECT_EQ(o.position(0.0), Eigen::Vector2d(1, 2));
  // Numerically integrate x' = v sin(psi t) and compare with the closed form.
  Eigen::Vector2d x(1, 2);
  const double dt = 1e-4;
  for (double t = 0.0; t < 10.0 - 1e-9; t += dt) x += dt * o.velocity(t + 0.5 * dt);
  EXPECT_NEAR((x - o.position(10.0)).norm(), 0.0, 1e-6);
  // Half a period later it is at the far end of its swing, 2 |v| / psi away.
  EXPECT_NEAR((o.position(M_PI / 0.4) - o.swing_end()).norm(), 0.0, 1e-12);
  EXPECT_NEAR((o.swing_end() - o.start_m).norm(), 2.0 * 0.5 / 0.4, 1e-12);
}

}  // namespace
}  // namespace conav::sim
