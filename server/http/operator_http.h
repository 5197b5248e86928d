#pragma once

#include <atomic>
#include <memory>
#include <string>
#include <thread>

#include "server/http/latest_cameras.h"
#include "server/session/auth_throttle.h"
#include "server/session/session_manager.h"
#include "server/session/thread_priority.h"

namespace conav::http {

/// The operator page's server (conav-server's `http_listen`): the page's files at "/",
/// the session list at GET /api/sessions (API key in "Authorization: Bearer KEY"), and one
/// session live over the WebSocket /api/live (credentials in its first message, never in a
/// URL). Sessions are read through the SessionManager, with the same checks as Watch, and
/// failed credentials are throttled as the gRPC service's are. The session's camera, when it
/// has one, goes over the same WebSocket as binary messages (16 bytes: the frame's number and
/// capture time, little-endian; then the JPEG), each frame once, when nothing else is being
/// written.
/// One thread of its own; a bad or slow client costs only its own connection.
class OperatorHttp {
 public:
  struct Options {
    std::string listen = "127.0.0.1:8080";  ///< host:port; port 0: any free port.
    double frame_hz = 25.0;                 ///< Live updates per second (the page asks >= 20).
    std::size_t max_connections = 64;       ///< Past it: 503.
    /// Peers whose X-Forwarded-For names the real client, for the throttle.
    std::vector<std::string> trusted_proxies;
    /// Failed API keys (401/403 from /api/sessions) and failed WebSocket credentials are
    /// answered late by this throttle, shared with the gRPC service; one of its own if none.
    std::shared_ptr<session::AuthThrottle> throttle;
    /// The sessions' camera frames (the service's camera hook puts them); none: no camera.
    std::shared_ptr<const LatestCameras> cameras = nullptr;
    /// The serving thread's (streams first).
    session::ThreadPriority priority = session::ThreadPriority::kNormal;
  };

  /// Listens at once. @throws std::runtime_error when it cannot.
  OperatorHttp(Options options, session::SessionManager& manager);
  /// Closes every connection and joins the thread.
  ~OperatorHttp();
  OperatorHttp(const OperatorHttp&) = delete;
  OperatorHttp& operator=(const OperatorHttp&) = delete;

  /// The port bound.
  int port() const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace conav::http
