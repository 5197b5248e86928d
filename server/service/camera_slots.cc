#include "server/service/camera_slots.h"

namespace conav::service {

void CameraSlots::put(const std::string& session_id, std::shared_ptr<const v1::CameraFrame> frame,
                      const void* stream) {
  std::shared_ptr<const v1::CameraFrame> old;  // Freed outside the lock.
  const std::lock_guard lock(mutex_);
  Slot& slot = slots_[session_id];
  old = std::move(slot.latest.frame);
  slot.latest.frame = std::move(frame);
  slot.latest.number = ++put_;  // Never reused, even after a clear(): a watcher's last stays older.
  slot.stream = stream;
}

CameraSlots::Latest CameraSlots::latest(const std::string& session_id) const {
  const std::lock_guard lock(mutex_);
  const auto it = slots_.find(session_id);
  return it == slots_.end() ? Latest{} : it->second.latest;
}

void CameraSlots::clear(const std::string& session_id, const void* stream) {
  const std::lock_guard lock(mutex_);
  const auto it = slots_.find(session_id);
  if (it != slots_.end() && it->second.stream == stream) slots_.erase(it);
}

}  // namespace conav::service
