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
  void put(const std::string& session_id, std::shared_ptr<const v1::CameraFrame> frame);
  Latest latest(const std::string& session_id) const;
  /// The session's camera stream ended: what it left is no longer live.
  void clear(const std::string& session_id);

 private:
  mutable std::mutex mutex_;
  std::unordered_map<std::string, Latest> slots_;
  std::uint64_t put_ = 0;
};

}  // namespace conav::service
