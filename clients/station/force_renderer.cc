#include "clients/station/force_renderer.h"

namespace conav::clients {

ForceRenderer::Rendered ForceRenderer::render(const Eigen::Vector3d& stylus_m,
                                              const PilotLink::Current& c, Clock::time_point now) {
  Rendered r;
  double scale = 0.0;
  if (c.born_s) {
    const Clock::time_point born = steady_time(*c.born_s);
    scale = force_scale(born, now, options_.max_setpoint_age, options_.ramp);
    r.setpoint_age_s = steady_seconds(now) - *c.born_s;
    const bool stale = now - born > options_.max_setpoint_age;
    if (stale != fading_) {
      fading_ = stale;
      r.fading_changed = stale;
    }
  }
  if (scale == 0.0) return r;
  const StylusMapping::Command command = options_.mapping.to_command(stylus_m);
  const guidance::SetpointForce f = guidance::force_at(
      c.setpoint,
      guidance::command_velocity(c.setpoint, command.speed_mps, command.yaw_rate_radps));
  r.force_n = scale * options_.mapping.to_stylus_force(f.haptic.linear_n, f.haptic.angular_n,
                                                       c.setpoint.max_force_n);
  return r;
}

void run_force_loop(
    devices::HapticDevice& device, const PilotLink& link, ForceRenderer& renderer,
    const std::atomic<bool>& stop,
    const std::function<void(const ForceRenderer::Rendered&, const devices::StylusSample&,
                             bool fresh)>& on_rendered) {
  Clock::time_point last_stamp{};
  std::optional<devices::StylusSample> last_sample;
  while (!stop) {
    auto sample = device.wait_for_sample(last_stamp, std::chrono::milliseconds(50));
    const bool fresh = sample.has_value();
    if (!fresh) sample = last_sample;
    if (!sample) continue;
    last_sample = sample;
    last_stamp = sample->stamp;
    const ForceRenderer::Rendered r =
        renderer.render(sample->position_m, link.current(), Clock::now());
    device.command_force(r.force_n);
    if (on_rendered) on_rendered(r, *sample, fresh);
  }
  device.command_force(Eigen::Vector3d::Zero());
}

}  // namespace conav::clients
