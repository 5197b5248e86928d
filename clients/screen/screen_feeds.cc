#include "clients/screen/screen_feeds.h"

#include <cmath>

#include "clients/common/cancel_on_stop.h"
#include "conav/v1/conav.grpc.pb.h"

namespace conav::clients {

grpc::Status watch_camera(const std::shared_ptr<grpc::Channel>& channel, const SessionLogin& login,
                          LatestFrame& latest, const std::atomic<bool>& stop) {
  std::uint64_t received = 0;
  const auto open = [&](v1::CoNav::Stub& stub, grpc::ClientContext& ctx) {
    v1::WatchCameraRequest request;
    request.set_session_id(login.session_id);
    return stub.WatchCamera(&ctx, request);
  };
  const auto body = [&](grpc::ClientReaderInterface<v1::CameraFrame>& reader,
                        grpc::ClientContext& ctx) {
    const CancelOnStop canceller(ctx, stop);
    bool streamed = false;
    v1::CameraFrame frame;
    while (reader.Read(&frame)) {
      streamed = true;
      auto shown = std::make_shared<ScreenFrame>();
      shown->number = ++received;
      shown->image_stamp_s = frame.image_stamp_s();
      shown->jpeg = std::move(*frame.mutable_data());
      latest.put(std::move(shown));
    }
    return streamed;
  };
  return run_session_stream(channel, login, stop, "conav-station: screen: camera", open, body);
}

void WatchedPath::set_path(std::vector<std::array<double, 2>> path) {
  const std::lock_guard lock(mutex_);
  path_ = std::move(path);
}

void WatchedPath::set_robot(Pose robot) {
  const std::lock_guard lock(mutex_);
  robot_ = robot;
}

std::vector<std::array<double, 2>> WatchedPath::ahead(double range_m) const {
  const std::lock_guard lock(mutex_);
  std::vector<std::array<double, 2>> out;
  if (path_.empty()) return out;
  // From the path's point nearest the robot on: what is behind it is driven already.
  std::size_t nearest = 0;
  double best = INFINITY;
  for (std::size_t i = 0; i < path_.size(); ++i) {
    const double d = std::hypot(path_[i][0] - robot_.x, path_[i][1] - robot_.y);
    if (d < best) best = d, nearest = i;
  }
  const double c = std::cos(robot_.yaw), s = std::sin(robot_.yaw);
  for (std::size_t i = nearest; i < path_.size(); ++i) {
    const double dx = path_[i][0] - robot_.x, dy = path_[i][1] - robot_.y;
    if (std::hypot(dx, dy) > range_m) break;
    out.push_back({c * dx + s * dy, -s * dx + c * dy});
  }
  return out;
}

grpc::Status watch_path(const std::shared_ptr<grpc::Channel>& channel, const SessionLogin& login,
                        WatchedPath& path, const std::atomic<bool>& stop) {
  const auto open = [&](v1::CoNav::Stub& stub, grpc::ClientContext& ctx) {
    v1::WatchRequest request;
    request.set_session_id(login.session_id);
    request.set_rate_hz(5.0);
    return stub.Watch(&ctx, request);
  };
  const auto body = [&](grpc::ClientReaderInterface<v1::SessionSnapshot>& reader,
                        grpc::ClientContext& ctx) {
    const CancelOnStop canceller(ctx, stop);
    bool streamed = false;
    v1::SessionSnapshot snapshot;
    while (reader.Read(&snapshot)) {
      streamed = true;
      const auto& p = snapshot.info().robot_pose();
      path.set_robot({p.x_m(), p.y_m(), p.theta_rad()});
      // Sent when it changes: a snapshot without one keeps the last.
      if (snapshot.path_size() > 0) {
        std::vector<std::array<double, 2>> points;
        for (const auto& q : snapshot.path()) points.push_back({q.x_m(), q.y_m()});
        path.set_path(std::move(points));
      }
    }
    return streamed;
  };
  return run_session_stream(channel, login, stop, "conav-station: screen: path", open, body);
}

}  // namespace conav::clients
