#include "clients/robot/odometry_stream.h"

#include <stdexcept>
#include <thread>

#include "clients/common/cancel_on_stop.h"
#include "clients/common/connection.h"
#include "proto/convert/geometry_wire.h"
#include "server/config/pose_text.h"

namespace conav::clients {

geometry::Pose2 odom_origin(const std::shared_ptr<grpc::Channel>& channel,
                            const std::string& session, const std::string& token,
                            const std::string& origin_text) {
  // Asked even with an origin given: wrong credentials are said at start, not at the stream.
  auto stub = v1::CoNav::NewStub(channel);
  grpc::ClientContext ctx;
  authorize(ctx, session, token);
  v1::GetSessionRequest req;
  req.set_session_id(session);
  v1::SessionInfo info;
  const grpc::Status s = stub->GetSession(&ctx, req, &info);
  if (!s.ok()) throw std::runtime_error(describe(s));
  return origin_text.empty() ? convert::from_proto(info.start())
                             : config::parse_pose_text(origin_text);
}

bool OdometryStream::operator()(Stream& stream, grpc::ClientContext& ctx) {
  bool streamed = false;
  std::string replica;  // Who drives it on this stream (for the drive log).
  // Each state sent has its command back within a round trip: one that has not come in
  // kReplySilence, the stream is dead however it looks (and the base already stopped).
  CancelOnStop watchdog(ctx, stop_, kReplySilence);
  auto next = Clock::now();
  while (!stop_) {
    next += std::chrono::microseconds(1'000'000 / rate_hz_);
    std::this_thread::sleep_until(next);
    watchdog.touch();  // Counted only while a Write or its Read waits.
    const auto odom = base_.latest_odometry();
    if (!odom || !hold_.fresh(Clock::now(), odom->stamp)) continue;  // Nothing true to send.
    v1::RobotState state;
    state.set_seq(++seq_);
    *state.mutable_pose() = convert::to_proto(odom_to_map(origin_, odom->pose));
    state.set_speed_mps(odom->speed_mps);
    state.set_yaw_rate_radps(odom->yaw_rate_radps);
    state.set_relocalizations(odom->relocalizations);
    v1::DriveCommand cmd;
    const auto sent = Clock::now();
    if (!stream.Write(state) || !stream.Read(&cmd)) break;
    round_trips_us_.add(std::chrono::duration<double, std::micro>(Clock::now() - sent).count());
    if (!streamed) {
      const auto& initial = ctx.GetServerInitialMetadata();
      const auto it = initial.find("x-conav-replica");
      if (it != initial.end()) replica.assign(it->second.data(), it->second.size());
    }
    streamed = true;
    log(cmd, replica);
    hold_.on_command(cmd.rejected() ? 0.0 : cmd.speed_mps(),
                     cmd.rejected() ? 0.0 : cmd.yaw_rate_radps(), Clock::now());
  }
  return streamed;
}

void OdometryStream::log(const v1::DriveCommand& cmd, const std::string& replica) {
  if (drive_log_ == nullptr) return;
  std::fprintf(drive_log_,
               "{\"t_s\":%.6f,\"speed_mps\":%.6f,\"yaw_rate_radps\":%.6f,"
               "\"pilot_stale\":%s,\"rejected\":%s,\"pilot_seq\":%llu,"
               "\"pilot_stamp_s\":%.6f,\"shielded\":%s,\"held\":%s,\"replica\":\"%s\"}\n",
               std::chrono::duration<double>(Clock::now().time_since_epoch()).count(),
               cmd.speed_mps(), cmd.yaw_rate_radps(), cmd.pilot_stale() ? "true" : "false",
               cmd.rejected() ? "true" : "false", static_cast<unsigned long long>(cmd.pilot_seq()),
               cmd.pilot_stamp_s(), cmd.shielded() ? "true" : "false",
               cmd.held() ? "true" : "false", replica.c_str());
}

}  // namespace conav::clients
