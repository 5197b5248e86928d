#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>

#include "conav/v1/conav.pb.h"
#include "server/session/session_manager.h"
#include "server/session/thread_priority.h"

namespace conav::foxglove_ws {

/// A live Foxglove WebSocket endpoint (conav-server's `foxglove_listen`): the Foxglove
/// WebSocket protocol v1 (foxglove/ws-protocol's docs/spec.md) under either subprotocol name
/// clients use, `foxglove.websocket.v1` or `foxglove.sdk.v1`. A client gets `serverInfo`,
/// then `advertise` for every session's channels (and `advertise` / `unadvertise` as sessions
/// come and go), subscribes to what it wants, and gets binary message-data frames; problems
/// are `status` messages. Channels per session, topics under /conav/SESSION_ID/ (README,
/// "Open it in Foxglove"): `scene`, `robot`, `force`, `scan` (when the robot sends scans),
/// `camera` (when it sends its camera) and
/// `/tf` in Foxglove's own schemas,
/// `guidance` and `command` as conav.v1's GuidanceReply and PilotCommand; every channel
/// `protobuf` with its FileDescriptorSet.
///
/// The protocol has no credentials: every session is visible to every client, so it listens
/// on loopback unless the config says insecure (docs/security.md). A slow client never slows
/// a stream: the streams only leave their latest exchange in a slot (nothing at all while no
/// client subscribes to one), messages are built on this endpoint's own thread at
/// `rate_hz`, and each client's queue is bounded and drops its oldest (`dropped()`).
class FoxgloveServer {
 public:
  struct Options {
    std::string listen = "127.0.0.1:8765";  ///< host:port; port 0: any free port.
    double rate_hz = 20.0;                  ///< Messages per channel per second.
    std::size_t max_connections = 16;       ///< Past it: 503.
    std::size_t max_queued = 256;           ///< A client's queue; past it the oldest goes.
    std::string name = "conav-server";      ///< serverInfo's.
    session::ThreadPriority priority = session::ThreadPriority::kNormal;
    std::size_t max_queued_bytes = 16 << 20;  ///< A client's queue's bytes (camera frames).
  };

  /// Listens at once. @throws std::runtime_error when it cannot.
  FoxgloveServer(Options options, session::SessionManager& manager);
  /// Closes every connection and joins the thread.
  ~FoxgloveServer();
  FoxgloveServer(const FoxgloveServer&) = delete;
  FoxgloveServer& operator=(const FoxgloveServer&) = delete;

  int port() const;
  /// From a pilot stream: the session's latest exchange, for the guidance and command
  /// channels. Copies into the session's slot (no allocation once it has held one as long);
  /// returns at once while no client subscribes to either.
  void on_pilot(const session::Session& s, const v1::PilotCommand& command,
                const v1::GuidanceReply& reply);
  /// From UpdateObstacles: a robot's scan, for the session's scan channel (foxglove.LaserScan);
  /// returns at once while no client subscribes to one.
  void on_scan(const session::Session& s, const v1::LaserScan& scan);
  /// From the Camera stream: a frame for the session's camera channel
  /// (foxglove.CompressedImage); returns at once while no client subscribes to one.
  void on_camera(const session::Session& s, const v1::CameraFrame& frame);
  /// Messages dropped from slow clients' queues so far.
  std::uint64_t dropped() const;
  /// Clients connected now.
  std::size_t clients() const;

  struct Impl;

 private:
  /// A message for the session's channel of `kind`, sent to its subscribers from the
  /// endpoint's thread (messages that come from unary calls, not the tick).
  void post(const std::string& session_id, int kind, std::uint64_t ns, std::string payload);

  std::shared_ptr<Impl> impl_;
};

}  // namespace conav::foxglove_ws
