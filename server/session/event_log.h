#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "server/core/planning/tree.h"

namespace conav::session {

/// Something observers are told about (Watch's `events`).
struct SessionEvent {
  enum class Kind : std::uint8_t { kReady, kFailed, kNewPath, kAtGoal };
  Kind kind = Kind::kReady;
  planning::NodeId path_id = planning::kNoNode;  ///< With kNewPath: the new path's first node.
};

/// The events since the last drain, in a fixed ring: recording one never allocates (it happens
/// inside a guidance step), and when observers drain too slowly the oldest are dropped.
class EventLog {
 public:
  static constexpr std::size_t kCapacity = 64;

  void push(SessionEvent e) {
    ring_[(first_ + size_) % kCapacity] = e;
    if (size_ < kCapacity) {
      ++size_;
    } else {
      first_ = (first_ + 1) % kCapacity;
    }
  }
  /// The events in order, and the log emptied.
  std::vector<SessionEvent> drain() {
    std::vector<SessionEvent> out;
    out.reserve(size_);
    for (std::size_t i = 0; i < size_; ++i) out.push_back(ring_[(first_ + i) % kCapacity]);
    first_ = size_ = 0;
    return out;
  }

 private:
  std::array<SessionEvent, kCapacity> ring_{};
  std::size_t first_ = 0;
  std::size_t size_ = 0;
};

}  // namespace conav::session
