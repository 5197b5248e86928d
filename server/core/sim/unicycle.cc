#include "server/core/sim/unicycle.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "server/core/common/check.h"
#include "server/core/geometry/angle.h"
#include "server/core/guidance/setpoint_force.h"

namespace conav::sim {

std::string_view to_string(RobotKind kind) {
  return kind == RobotKind::kUnicycle ? "unicycle" : "point";
}

RobotKind parse_robot_kind(std::string_view name) {
  if (name == "point") return RobotKind::kPoint;
  if (name == "unicycle") return RobotKind::kUnicycle;
  throw std::invalid_argument("unknown robot '" + std::string(name) +
                              "'; robots are: point, unicycle");
}

void validate(const UnicycleParams& p) {
  const auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  CONAV_THROW_UNLESS(positive(p.max_speed_mps),
                     "robot: max_speed_mps must be > 0, got " << p.max_speed_mps);
  CONAV_THROW_UNLESS(positive(p.max_yaw_rate_radps),
                     "robot: max_yaw_rate_radps must be > 0, got " << p.max_yaw_rate_radps);
  CONAV_THROW_UNLESS(positive(p.max_accel_mps2),
                     "robot: max_accel_mps2 must be > 0, got " << p.max_accel_mps2);
  CONAV_THROW_UNLESS(positive(p.max_yaw_accel_radps2),
                     "robot: max_yaw_accel_radps2 must be > 0, got " << p.max_yaw_accel_radps2);
}

namespace {

double toward(double from, double to, double max_step) {
  return from + std::clamp(to - from, -max_step, max_step);
}

}  // namespace

void step_unicycle(UnicycleState& s, double v_cmd, double w_cmd, const UnicycleParams& p,
                   double dt_s) {
  if (!std::isfinite(v_cmd) || !std::isfinite(w_cmd)) v_cmd = w_cmd = 0.0;
  v_cmd = std::clamp(v_cmd, -p.max_speed_mps, p.max_speed_mps);
  w_cmd = std::clamp(w_cmd, -p.max_yaw_rate_radps, p.max_yaw_rate_radps);
  s.speed_mps = toward(s.speed_mps, v_cmd, p.max_accel_mps2 * dt_s);
  s.yaw_rate_radps = toward(s.yaw_rate_radps, w_cmd, p.max_yaw_accel_radps2 * dt_s);
  s.pose = guidance::predict_pose(s.pose, s.speed_mps, s.yaw_rate_radps, dt_s);
}

}  // namespace conav::sim
