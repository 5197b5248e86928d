#include "server/http/latest_cameras.h"

namespace conav::http {

void LatestCameras::put(const std::string& session_id, std::string_view jpeg, double image_stamp_s,
                        std::chrono::steady_clock::time_point now) {
  {
    const std::lock_guard lock(mutex_);
    const auto it = kept_.find(session_id);
    if (it != kept_.end() && now - it->second.at < min_gap_) return;
  }
  // Copied outside the lock: a large frame does not hold up the page's readers.
  auto bytes = std::make_shared<const std::string>(jpeg);
  const std::lock_guard lock(mutex_);
  std::erase_if(kept_, [&](const auto& k) { return now - k.second.at > kForget; });
  kept_[session_id] = Kept{Frame{++number_, image_stamp_s, std::move(bytes)}, now};
}

std::optional<LatestCameras::Frame> LatestCameras::latest(const std::string& session_id) const {
  const std::lock_guard lock(mutex_);
  const auto it = kept_.find(session_id);
  if (it == kept_.end()) return std::nullopt;
  return it->second.frame;
}

}  // namespace conav::http
