#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "server/core/planning/tree.h"

namespace conav::session {

/// Something observers are told about (Watch's `events`, the operator page's event log).
struct SessionEvent {
  enum class Kind : std::uint8_t {
    kReady,         ///< The tree came: guidance is live.
    kFailed,        ///< Planning could not connect the start.
    kNewPath,       ///< Algorithm 3 (or a reroute) offered another path.
    kAtGoal,        ///< The robot reached the goal.
    kPlanning,      ///< The session waits for its tree (made, or taken up from a store).
    kRejected,      ///< A pilot command was not usable (the first of a run of them).
    kQpInfeasible,  ///< The CBF QP had no solution (the first step of a run of them).
    kPilotStale,    ///< The pilot went silent past the timeout: the robot gets zero twist.
    kRelocalized,   ///< The robot's localization jumped; the guidance took up the new pose.
  };
  Kind kind = Kind::kReady;
  planning::NodeId path_id = planning::kNoNode;  ///< With kNewPath: the new path's first node.
  double stamp_s = 0.0;                          ///< The session clock when it happened (s).
};

/// A stable name for the kind ("ready", "failed", "new-path", "at-goal", "planning",
/// "rejected", "qp-infeasible", "pilot-stale", "relocalized"): the operator page's classes, JSON's
/// "kind".
const char* kind_name(SessionEvent::Kind kind);
/// What Watch says about it: "ready", "new path 17", "failed: WHY", "pilot stale", ...
std::string describe(const SessionEvent& e, const std::string& failure);

/// The latest events in a fixed ring, numbered: recording one never allocates (it happens
/// inside a guidance step). Each observer keeps its own cursor (the number of the next event
/// it wants), so observers never take events from one another; one that reads too slowly
/// misses the oldest.
class EventLog {
 public:
  static constexpr std::size_t kCapacity = 64;

  void push(SessionEvent e) {
    ring_[next_ % kCapacity] = e;
    ++next_;
  }
  /// The events numbered `*cursor` on (those still kept), in order; `*cursor` moves past them.
  std::vector<SessionEvent> since(std::uint64_t* cursor) const {
    const std::uint64_t oldest = next_ > kCapacity ? next_ - kCapacity : 0;
    std::uint64_t i = *cursor < oldest ? oldest : *cursor;
    std::vector<SessionEvent> out;
    if (i < next_) out.reserve(next_ - i);
    for (; i < next_; ++i) out.push_back(ring_[i % kCapacity]);
    *cursor = next_;
    return out;
  }
  /// The number the next event will have (a cursor that skips everything so far).
  std::uint64_t next() const { return next_; }

 private:
  std::array<SessionEvent, kCapacity> ring_{};
  std::uint64_t next_ = 0;
};

}  // namespace conav::session
