#include "clients/robot/base_hold.h"

#include <cstdio>
#include <cstring>
#include <thread>

namespace conav::clients {

void BaseHold::on_command(double speed_mps, double yaw_rate_radps, Clock::time_point now) {
  const std::lock_guard lock(mutex_);
  deadman_.on_command(speed_mps, yaw_rate_radps, now);
}

BaseHold::Twist BaseHold::twist(Clock::time_point now,
                                std::optional<Clock::time_point> odometry_stamp) const {
  if (!fresh(now, odometry_stamp)) return {0.0, 0.0, "odometry stale"};
  const std::lock_guard lock(mutex_);
  const Deadman::Twist t = deadman_.current(now);
  if (t.expired) return {0.0, 0.0, "deadman"};
  return {t.speed_mps, t.yaw_rate_radps, "server"};
}

void run_base_loop(devices::RobotBase& base, const BaseHold& hold, std::chrono::milliseconds period,
                   const std::function<std::optional<Clock::time_point>()>& odometry_stamp,
                   const std::function<void()>& tick, const std::atomic<bool>& stop) {
  bool was_moving = true;
  const char* was_why = "";
  auto next = Clock::now();
  while (!stop) {
    next += period;
    std::this_thread::sleep_until(next);
    const Clock::time_point now = Clock::now();
    const BaseHold::Twist t = hold.twist(now, odometry_stamp());
    base.command_twist(t.speed_mps, t.yaw_rate_radps);
    const bool moving = t.speed_mps != 0.0 || t.yaw_rate_radps != 0.0;
    if (moving != was_moving || std::strcmp(t.why, was_why) != 0) {
      was_moving = moving;
      was_why = t.why;
      std::printf("conav-robot: t=%.3f twist %.3f %.3f (%s)\n",
                  std::chrono::duration<double>(now.time_since_epoch()).count(), t.speed_mps,
                  t.yaw_rate_radps, t.why);
      std::fflush(stdout);
    }
    if (tick) tick();
  }
  base.command_twist(0.0, 0.0);
}

}  // namespace conav::clients
