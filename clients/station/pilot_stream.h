#pragma once

#include <atomic>
#include <cstdint>

#include <grpcpp/grpcpp.h>

#include "clients/common/pilot_link.h"
#include "clients/station/station_options.h"
#include "clients/station/station_stats.h"
#include "conav/v1/conav.grpc.pb.h"
#include "devices/api/haptic_device.h"

namespace conav::clients {

/// One Pilot stream's body (run_session_stream's), pipelined: this thread sends a command at
/// --rate-hz whatever the replies do (the stylus's command now, asking for the set-point one
/// round trip ahead unless --no-predict), skipping a tick while --max-in-flight commands are
/// unanswered; a reader thread matches each reply to its command in the link. The stream is
/// cancelled only when stopping (a stream that ended keeps the server's status). At the goal
/// with --exit-at-goal it sets `stop`.
class PilotStream {
 public:
  using Stream = grpc::ClientReaderWriterInterface<v1::PilotCommand, v1::GuidanceReply>;

  PilotStream(const StationOptions& options, devices::HapticDevice& device, PilotLink& link,
              StationStats& stats, std::atomic<bool>& stop)
      : o_(options), device_(device), link_(link), stats_(stats), stop_(stop) {}

  /// Streams until the stream breaks or `stop`; whether a reply came.
  bool operator()(Stream& stream, grpc::ClientContext& ctx);

 private:
  const StationOptions& o_;
  devices::HapticDevice& device_;
  PilotLink& link_;
  StationStats& stats_;
  std::atomic<bool>& stop_;
  std::uint64_t seq_ = 0;  ///< Across streams: the server orders a session's commands by it.
};

/// The simulated device's servo loop (--device sim), at --device-hz: each step one stylus
/// sample, the simulated pilot's hand disagreeing for a while when asked to.
void run_sim_device(devices::SimHapticDevice& sim, const StationOptions& options,
                    const std::atomic<bool>& stop);

}  // namespace conav::clients
