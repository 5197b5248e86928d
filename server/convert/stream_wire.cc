#include "server/convert/stream_wire.h"

#include <cmath>
#include <sstream>

#include "proto/convert/geometry_wire.h"
#include "proto/convert/reply_wire.h"
#include "proto/convert/wire_limits.h"

namespace conav::convert {
namespace {

bool finite_all(std::initializer_list<double> values) {
  for (double v : values) {
    if (!std::isfinite(v)) return false;
  }
  return true;
}

}  // namespace

WireProblem pilot_command_problem(const v1::PilotCommand& c) {
  // The message is built only for a problem: a stream per command cost as much as the
  // guidance step (docs/threading.md, "What a command costs").
  const auto problem = [](std::string_view reason, const auto&... parts) {
    std::ostringstream s;
    (s << ... << parts);
    return WireProblem{reason, s.str()};
  };
  if (c.has_velocity_mps()) {
    const double vx = c.velocity_mps().x(), vy = c.velocity_mps().y();
    if (!finite_all({vx, vy})) {
      return problem("non_finite", "velocity_mps must be finite, got (", vx, ", ", vy, ")");
    }
    if (std::hypot(vx, vy) > kMaxCommandSpeedMps) {
      return problem("out_of_range", "velocity_mps is ", std::hypot(vx, vy), " m/s; at most ",
                     kMaxCommandSpeedMps);
    }
  } else if (!finite_all({c.speed_mps(), c.yaw_rate_radps()})) {
    return problem("non_finite", "speed_mps and yaw_rate_radps must be finite, got ", c.speed_mps(),
                   " and ", c.yaw_rate_radps());
  } else if (std::abs(c.speed_mps()) > kMaxCommandSpeedMps) {
    return problem("out_of_range", "speed_mps is ", c.speed_mps(), "; at most ",
                   kMaxCommandSpeedMps, " in magnitude");
  } else if (std::abs(c.yaw_rate_radps()) > kMaxCommandYawRateRadps) {
    return problem("out_of_range", "yaw_rate_radps is ", c.yaw_rate_radps(), "; at most ",
                   kMaxCommandYawRateRadps);
  }
  if (!(std::isfinite(c.stamp_s()) && c.stamp_s() >= 0.0)) {
    return problem("non_finite", "stamp_s must be finite and >= 0, got ", c.stamp_s());
  }
  if (!(c.predict_s() >= 0.0 && c.predict_s() <= kMaxPredictS)) {
    return problem(std::isfinite(c.predict_s()) ? "out_of_range" : "non_finite",
                   "predict_s must be in [0, ", kMaxPredictS, "] s, got ", c.predict_s());
  }
  return {};
}

session::PilotInput from_proto(const v1::PilotCommand& c) {
  session::PilotInput in;
  in.seq = c.seq();
  in.stamp_s = c.stamp_s();
  in.predict_s = c.predict_s();
  in.planar = c.has_velocity_mps();
  in.velocity_mps = from_proto(c.velocity_mps());
  in.speed_mps = c.speed_mps();
  in.yaw_rate_radps = c.yaw_rate_radps();
  return in;
}

void fill(const session::PilotResult& r, v1::GuidanceReply* out) {
  out->set_planning(r.planning);
  out->set_server_stamp_s(r.server_stamp_s);
  out->set_robot_state_age_s(r.robot_state_age_s);
  out->set_late(r.late);
  out->set_lag_s(r.lag_s);
  out->set_predicted_s(r.predicted_s);
  fill(r.setpoint, out);
  if (r.planning) return;
  const guidance::GuidanceOutput& o = r.out;
  *out->mutable_force_n() = to_proto(o.force_n);
  *out->mutable_raw_force_n() = to_proto(o.raw_force_n);
  out->set_force_linear_n(o.haptic.linear_n);
  out->set_force_angular_n(o.haptic.angular_n);
  *out->mutable_u_clf_mps() = to_proto(o.u_clf_mps);
  *out->mutable_u_cbf_mps() = to_proto(o.u_cbf_mps);
  *out->mutable_temp_goal_m() = to_proto(o.temp_goal_m);
  if (o.path_id != planning::kNoNode) out->set_path_id(o.path_id);
  out->set_new_path(o.new_path);
  out->set_at_goal(o.at_goal);
  out->set_qp_infeasible(o.qp_infeasible);
  out->set_zero_command(o.zero_command);
  out->set_force_limited(r.force_limited);
  out->set_output_invalid(r.output_invalid);
  out->set_robot_lost(r.robot_lost);
  if (o.invalid_input) {
    out->set_rejected(true);
    out->set_reject_reason("the guidance refused a non-finite state");
  }
}

void clear_for_reuse(v1::GuidanceReply* r) {
  v1::Vector2* const kept[] = {r->release_force_n(), r->release_raw_force_n(),
                               r->release_u_clf_mps(), r->release_u_cbf_mps(),
                               r->release_temp_goal_m()};
  r->Clear();
  for (v1::Vector2* v : kept) {
    if (v != nullptr) v->Clear();
  }
  r->set_allocated_force_n(kept[0]);
  r->set_allocated_raw_force_n(kept[1]);
  r->set_allocated_u_clf_mps(kept[2]);
  r->set_allocated_u_cbf_mps(kept[3]);
  r->set_allocated_temp_goal_m(kept[4]);
}

void clear_for_reuse(v1::DriveCommand* c) {
  v1::Vector2* const kept = c->release_velocity_mps();
  c->Clear();
  if (kept != nullptr) kept->Clear();
  c->set_allocated_velocity_mps(kept);
}

WireProblem robot_state_problem(const v1::RobotState& r) {
  const v1::Pose2D& p = r.pose();
  if (!finite_all({p.x_m(), p.y_m(), p.theta_rad(), r.speed_mps(), r.yaw_rate_radps()})) {
    return {"non_finite", "pose, speed and yaw rate must be finite"};
  }
  if (std::abs(p.x_m()) > kMaxCoordinateM || std::abs(p.y_m()) > kMaxCoordinateM) {
    std::ostringstream s;
    s << "pose (" << p.x_m() << ", " << p.y_m() << ") is beyond " << kMaxCoordinateM << " m";
    return {"out_of_range", s.str()};
  }
  return {};
}

session::RobotInput from_proto(const v1::RobotState& r) {
  return {from_proto(r.pose()), r.speed_mps(), r.yaw_rate_radps(), r.relocalizations()};
}

void fill(const session::DriveResult& d, v1::DriveCommand* out) {
  out->set_speed_mps(d.speed_mps);
  out->set_yaw_rate_radps(d.yaw_rate_radps);
  *out->mutable_velocity_mps() = to_proto(d.velocity_mps);
  out->set_pilot_stale(d.pilot_stale);
  out->set_pilot_seq(d.pilot_seq);
  out->set_pilot_stamp_s(d.pilot_stamp_s);
  out->set_shielded(d.shielded);
  out->set_held(d.held);
}

}  // namespace conav::convert
