#include "proto/convert/obstacles_wire.h"

#include <cmath>
#include <string>

#include "proto/convert/geometry_wire.h"
#include "proto/convert/wire_error.h"
#include "proto/convert/wire_limits.h"

namespace conav::convert {

DynamicObstacles from_proto(const v1::UpdateObstaclesRequest& req) {
  if (static_cast<std::size_t>(req.obstacles_size()) > kMaxDynamicObstacles) {
    throw WireError("at most " + std::to_string(kMaxDynamicObstacles) + " dynamic obstacles, got " +
                    std::to_string(req.obstacles_size()));
  }
  DynamicObstacles out;
  out.reserve(static_cast<std::size_t>(req.obstacles_size()));
  for (const v1::DynamicObstacle& o : req.obstacles()) {
    const v1::Circle& c = o.circle();
    const std::string name = "obstacle " + std::to_string(o.id());
    for (double v : {c.x_m(), c.y_m(), c.radius_m(), o.velocity_mps().x(), o.velocity_mps().y()}) {
      if (!std::isfinite(v)) {
        throw WireError(name + " has a non-finite value");
      }
    }
    if (!(c.radius_m() > 0.0)) {
      throw WireError(name + " needs a positive radius");
    }
    if (std::abs(c.x_m()) > kMaxCoordinateM || std::abs(c.y_m()) > kMaxCoordinateM) {
      throw WireError(name + "'s centre is beyond " + std::to_string(kMaxCoordinateM) + " m");
    }
    out.push_back(
        {o.id(), {Eigen::Vector2d(c.x_m(), c.y_m()), c.radius_m(), from_proto(o.velocity_mps())}});
  }
  return out;
}

void fill(const DynamicObstacles& obstacles,
          google::protobuf::RepeatedPtrField<v1::DynamicObstacle>* out) {
  for (const auto& [id, o] : obstacles) {
    v1::DynamicObstacle* d = out->Add();
    d->set_id(id);
    d->mutable_circle()->set_x_m(o.center.x());
    d->mutable_circle()->set_y_m(o.center.y());
    d->mutable_circle()->set_radius_m(o.radius_m);
    *d->mutable_velocity_mps() = to_proto(o.velocity_mps);
  }
}

}  // namespace conav::convert
