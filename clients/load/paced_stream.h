#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include <grpcpp/grpcpp.h>
#include <grpcpp/support/sync_stream.h>

#include "conav/v1/conav.pb.h"

namespace conav::load {

/// Round trips of one paced stream.
struct StreamStats {
  std::uint64_t sent = 0;
  std::uint64_t received = 0;
  std::uint64_t late = 0;  ///< Sent more than one period behind its schedule.
  std::vector<double> round_trip_us;
};

using Stream = grpc::ClientReaderWriterInterface<v1::PilotCommand, v1::GuidanceReply>;

/// Sends a pilot command every 1/rate_hz on `stream` until `duration` (a fixed schedule, so a
/// slow reply does not slow the sender), reads the replies on another thread, and measures
/// each round trip by its sequence number. Then closes its side and drains the replies.
StreamStats run_paced(Stream& stream, double rate_hz, std::chrono::duration<double> duration);

}  // namespace conav::load
