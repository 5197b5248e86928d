#include "clients/station/station_screen.h"

#include <nlohmann/json.hpp>

namespace conav::clients {

namespace {
/// Replies stop: past this the status line says the link is down.
constexpr auto kLinkSilentAfter = std::chrono::seconds(1);
/// How much of the path ahead the training overlay shows.
constexpr double kPathRangeM = 5.0;
}  // namespace

StationScreen::StationScreen(const StationOptions& options, StationStats& stats,
                             const PilotLink& link)
    : o_(options), stats_(stats), link_(link) {
  screen_ = std::make_unique<PilotScreen>(PilotScreen::Options{.listen = o_.screen_listen,
                                                               .insecure = o_.screen_insecure,
                                                               .show_path = o_.screen_show_path},
                                          frames_, [this] { return status(); });
  frames_.set_on_new([this] { screen_->frame_arrived(); });
}

void StationScreen::start(const std::shared_ptr<grpc::Channel>& channel,
                          const std::atomic<bool>& stop) {
  const SessionLogin login{o_.session, o_.token};
  camera_ = std::thread(
      [this, channel, login, &stop] { (void)watch_camera(channel, login, frames_, stop); });
  if (o_.screen_show_path) {
    path_watch_ = std::thread(
        [this, channel, login, &stop] { (void)watch_path(channel, login, path_, stop); });
  }
}

StationScreen::~StationScreen() {
  if (camera_.joinable()) camera_.join();
  if (path_watch_.joinable()) path_watch_.join();
}

std::string StationScreen::status() const {
  nlohmann::json j;
  {
    const std::lock_guard lock(stats_.mutex);
    j["link"] = stats_.last_reply && Clock::now() - *stats_.last_reply < kLinkSilentAfter;
    j["setpoint_age_ms"] = stats_.setpoint_age_s ? nlohmann::json(1e3 * *stats_.setpoint_age_s)
                                                 : nlohmann::json(nullptr);
    j["fading"] = stats_.fading;
    j["at_goal"] = stats_.at_goal;
    j["planning"] = stats_.planning;
    j["robot_lost"] = stats_.robot_lost;
  }
  j["round_trip_ms"] = 1e3 * link_.round_trip_s();
  if (o_.screen_show_path) j["path"] = path_.ahead(kPathRangeM);
  return j.dump();
}

}  // namespace conav::clients
