#pragma once

#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <unordered_map>

#include "conav/v1/conav.pb.h"

namespace conav::service {

/// Each session's latest camera frame, and nothing older: the robot's Camera stream leaves
/// its frames here, WatchCamera streams take the newest they have not sent. Its own lock,
/// held only to swap a pointer, so the pilot and robot streams (which never touch it) and
/// the camera's readers never wait on one another.
class CameraSlots {
 public:
  struct Latest {
    std::uint64_t number = 0;  ///< Counts frames put in any slot, from 1; 0: none yet.
    std::shared_ptr<const v1::CameraFrame> frame;
  };
  /// `stream` names the camera stream that puts it (any pointer unique to it).
  void put(const std::string& session_id, std::shared_ptr<const v1::CameraFrame> frame,
           const void* stream);
  Latest latest(const std::string& session_id) const;
  /// The session's camera stream `stream` ended: what it left is no longer live. A newer
  /// stream's frame stays (its predecessor's end may come after that stream's first frame).
  void clear(const std::string& session_id, const void* stream);

 private:
  mutable std::mutex mutex_;
  struct Slot {
    Latest latest;
    const void* stream = nullptr;
  };
  std::unordered_map<std::string, Slot> slots_;
  std::uint64_t put_ = 0;
};

}  // namespace conav::service
