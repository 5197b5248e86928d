#include "server/session/event_log.h"

namespace conav::session {

const char* kind_name(SessionEvent::Kind kind) {
  switch (kind) {
    case SessionEvent::Kind::kReady:
      return "ready";
    case SessionEvent::Kind::kFailed:
      return "failed";
    case SessionEvent::Kind::kNewPath:
      return "new-path";
    case SessionEvent::Kind::kAtGoal:
      return "at-goal";
    case SessionEvent::Kind::kPlanning:
      return "planning";
    case SessionEvent::Kind::kRejected:
      return "rejected";
    case SessionEvent::Kind::kQpInfeasible:
      return "qp-infeasible";
    case SessionEvent::Kind::kPilotStale:
      return "pilot-stale";
    case SessionEvent::Kind::kRelocalized:
      return "relocalized";
  }
  return "?";
}

std::string describe(const SessionEvent& e, const std::string& failure) {
  switch (e.kind) {
    case SessionEvent::Kind::kFailed:
      return "failed: " + failure;
    case SessionEvent::Kind::kNewPath:
      return "new path " + std::to_string(e.path_id);
    case SessionEvent::Kind::kAtGoal:
      return "at goal";
    case SessionEvent::Kind::kRejected:
      return "pilot command rejected";
    case SessionEvent::Kind::kQpInfeasible:
      return "QP infeasible";
    case SessionEvent::Kind::kPilotStale:
      return "pilot stale";
    default:
      return kind_name(e.kind);
  }
}

}  // namespace conav::session
