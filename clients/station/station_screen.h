#pragma once

#include <atomic>
#include <memory>
#include <string>
#include <thread>

#include <grpcpp/grpcpp.h>

#include "clients/common/pilot_link.h"
#include "clients/screen/pilot_screen.h"
#include "clients/screen/screen_feeds.h"
#include "clients/station/station_options.h"
#include "clients/station/station_stats.h"

namespace conav::clients {

/// conav-station's pilot screen (--screen-listen): the page, fed by the session's camera (and
/// with --screen-show-path its path) on threads of their own, and the status line from what
/// the station itself measured: the link's round trip, the set-point's age, the fade, the
/// goal. Listens at once (a bad --screen-listen is said before anything connects); feeds
/// once started, until `stop`; the destructor joins (set `stop` first).
class StationScreen {
 public:
  /// @throws std::runtime_error when the screen cannot listen (PilotScreen).
  StationScreen(const StationOptions& options, StationStats& stats, const PilotLink& link);
  /// Reads the session's streams on `channel` until `stop`.
  void start(const std::shared_ptr<grpc::Channel>& channel, const std::atomic<bool>& stop);
  ~StationScreen();
  StationScreen(const StationScreen&) = delete;
  StationScreen& operator=(const StationScreen&) = delete;

  std::string url() const { return screen_->url(); }

 private:
  std::string status() const;

  const StationOptions& o_;
  StationStats& stats_;
  const PilotLink& link_;
  LatestFrame frames_;
  WatchedPath path_;
  std::unique_ptr<PilotScreen> screen_;
  std::thread camera_, path_watch_;
};

}  // namespace conav::clients
