#pragma once

#include <functional>
#include <memory>
#include <string>

#include "clients/screen/latest_frame.h"

namespace conav::clients {

/// The pilot's screen (conav-station --screen-listen): a page at "/" that fills the window
/// with the robot's latest camera frame and one quiet status line, fed over the WebSocket
/// "/ws". Frames go latest wins with one in flight per page: the next is sent only once the
/// page says it painted the last (its {"painted": N}), so a slow page or browser gets fewer,
/// newer frames, never a queue. The status (a JSON object from `status`) goes `status_hz`
/// times a second. The page gets no credentials: the station holds them.
/// One thread of its own; a bad or slow page costs only its own connection.
class PilotScreen {
 public:
  struct Options {
    std::string listen = "127.0.0.1:0";  ///< HOST:PORT; port 0: any free port.
    bool insecure = false;               ///< Listen beyond loopback.
    bool show_path = false;              ///< The page draws the status's "path" (training).
    double status_hz = 5.0;
    std::size_t max_connections = 8;  ///< Past it a connection is closed at once.
  };
  using Status = std::function<std::string()>;

  /// Listens at once. @throws std::runtime_error naming --screen-listen when it cannot, or
  ///   when HOST is not a loopback address without `insecure`.
  PilotScreen(Options options, LatestFrame& frames, Status status);
  /// Closes every connection and joins the thread.
  ~PilotScreen();
  PilotScreen(const PilotScreen&) = delete;
  PilotScreen& operator=(const PilotScreen&) = delete;

  /// Wakes the pages for a new frame in `frames` (LatestFrame's on_new). Thread-safe.
  void frame_arrived();
  /// The page's address, http://HOST:PORT/.
  std::string url() const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace conav::clients
