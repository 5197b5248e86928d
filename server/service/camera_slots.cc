#include "server/service/camera_slots.h"

namespace conav::service {

void CameraSlots::put(const std::string& session_id, std::shared_ptr<const v1::CameraFrame> frame) {
  std::shared_ptr<const v1::CameraFrame> old;  // Freed outside the lock.
  const std::lock_guard lock(mutex_);
  Latest& l = slots_[session_id];
  old = std::move(l.frame);
  l.frame = std::move(frame);
  l.number = ++put_;  // Never reused, even after a clear(): a watcher's last sent stays older.
}

CameraSlots::Latest CameraSlots::latest(const std::string& session_id) const {
  const std::lock_guard lock(mutex_);
  const auto it = slots_.find(session_id);
  return it == slots_.end() ? Latest{} : it->second;
}

void CameraSlots::clear(const std::string& session_id) {
  const std::lock_guard lock(mutex_);
  slots_.erase(session_id);
}

}  // namespace conav::service
