#include "server/core/guidance/backup_check.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace conav::guidance {
namespace {

struct State {
  double x, y, theta, v, w;
};

double toward(double value, double target, double max_step) {
  return value + std::clamp(target - value, -max_step, max_step);
}

void step(State& s, const Twist& cmd, const BackupParams& p) {
  s.v = toward(s.v, cmd.speed_mps, p.accel_mps2 * p.step_s);
  s.w = toward(s.w, cmd.yaw_rate_radps, p.yaw_accel_radps2 * p.step_s);
  s.x += s.v * std::cos(s.theta) * p.step_s;
  s.y += s.v * std::sin(s.theta) * p.step_s;
  s.theta += s.w * p.step_s;
}

double margin_at(const State& s, double t, std::span<const MovingCircle> obstacles,
                 const BackupParams& p) {
  double m = std::numeric_limits<double>::infinity();
  for (const MovingCircle& o : obstacles) {
    const double ox = o.center.x() + o.velocity_mps.x() * t;
    const double oy = o.center.y() + o.velocity_mps.y() * t;
    const double r = o.radius_m + p.robot_radius_m;
    m = std::min(m, std::hypot(s.x - ox, s.y - oy) - std::sqrt(r * r + p.d_safe_m2));
  }
  return m;
}

}  // namespace

double backup_margin(const geometry::Pose2& pose, const Twist& now, const Twist& command,
                     std::span<const MovingCircle> obstacles, const BackupParams& p) {
  State held{pose.x, pose.y, pose.theta, now.speed_mps, now.yaw_rate_radps};
  double t = 0.0;
  double held_margin = margin_at(held, t, obstacles, p);
  for (; t < p.hold_s - 1e-9;) {
    step(held, command, p);
    t += p.step_s;
    held_margin = std::min(held_margin, margin_at(held, t, obstacles, p));
  }
  const double v = p.max_speed_mps, w = p.max_yaw_rate_radps;
  const Twist backups[] = {{0, 0}, {v, 0}, {-v, 0}, {v, w}, {v, -w}, {-v, w}, {-v, -w}};
  double best = -std::numeric_limits<double>::infinity();
  for (const Twist& b : backups) {
    State s = held;
    double m = held_margin;
    for (double tb = t; tb < t + p.horizon_s - 1e-9 && m > best;) {
      step(s, b, p);
      tb += p.step_s;
      m = std::min(m, margin_at(s, tb, obstacles, p));
    }
    best = std::max(best, m);
  }
  return best;
}

}  // namespace conav::guidance
