#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>

#include <grpcpp/grpcpp.h>

#include "clients/common/percentiles.h"
#include "clients/robot/base_hold.h"
#include "conav/v1/conav.grpc.pb.h"
#include "devices/api/robot_base.h"
#include "server/core/geometry/pose2.h"

namespace conav::clients {

/// The map-frame pose of the base's odom origin: `origin_text` ("x,y,theta") when given, else
/// the session's start (a LIMO's odometry starts at 0, 0, 0 where the session starts). Asks
/// the server for the session either way.
/// @throws std::runtime_error with the server's status as it came (NOT_FOUND, UNAUTHENTICATED,
///   ...) or a malformed pose.
geometry::Pose2 odom_origin(const std::shared_ptr<grpc::Channel>& channel,
                            const std::string& session, const std::string& token,
                            const std::string& origin_text);

/// One Robot stream's body (run_session_stream's): at `rate_hz`, the base's fresh odometry
/// (in the map frame) out, and each drive command back into the hold; stale odometry is not
/// forwarded. With a drive log, each command is written there as a JSON line (t_s on the
/// steady clock, the twist, pilot_stale, rejected, the pilot command's seq and stamp,
/// shielded, held, and the replica that sent it, from x-conav-replica).
class OdometryStream {
 public:
  /// How long one state may wait for its command before the stream is ended and asked again.
  static constexpr std::chrono::milliseconds kReplySilence{2000};

  using Stream = grpc::ClientReaderWriterInterface<v1::RobotState, v1::DriveCommand>;

  OdometryStream(devices::RobotBase& base, BaseHold& hold, geometry::Pose2 origin, int rate_hz,
                 std::FILE* drive_log, const std::atomic<bool>& stop)
      : base_(base),
        hold_(hold),
        origin_(origin),
        rate_hz_(rate_hz),
        drive_log_(drive_log),
        stop_(stop) {}

  /// Streams until the stream breaks or `stop`; whether it carried anything.
  bool operator()(Stream& stream, grpc::ClientContext& ctx);
  /// Odometry sent -> its drive command back, over every stream so far.
  const SampleReservoir& round_trips_us() const { return round_trips_us_; }

 private:
  void log(const v1::DriveCommand& cmd, const std::string& replica);

  devices::RobotBase& base_;
  BaseHold& hold_;
  const geometry::Pose2 origin_;
  const int rate_hz_;
  std::FILE* const drive_log_;
  const std::atomic<bool>& stop_;
  std::uint64_t seq_ = 0;
  SampleReservoir round_trips_us_;  ///< Bounded however long it runs.
};

}  // namespace conav::clients
