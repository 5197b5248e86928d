#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "server/core/geometry/pose2.h"
#include "server/report/scene_json.h"
#include "server/session/session_manager.h"

namespace conav::http {

/// The session list the page shows (GET /api/sessions): what ListSessions shows `caller`.
nlohmann::json session_list(const session::SessionManager& manager, const session::Caller& caller);
/// One session's row: state, poses, who is connected, tree size, planning time.
nlohmann::json session_json(const session::SessionInfo& info);

/// The drawing of a session as it stands: map, safety rings, tree (once it is there), path,
/// start and goal (report::scene_drawing's, so the page and conav-ctl replay's SVG agree).
report::Scene session_scene(const session::Session& s);

/// One page's view of one session, fed at the page's rate: the messages it is sent, in the
/// live protocol (README, "Operator page"). Not thread-safe: one connection's own.
class LiveFeed {
 public:
  explicit LiveFeed(std::shared_ptr<session::Session> session);

  /// {"type": "scene", "session": {...}, "drawing": DRAWING}: first, and again once the tree
  /// comes (the drawing then has it).
  nlohmann::json scene();
  /// {"type": "frame", "t": s, "session": {...}, "live": LAYER, "trail_add": [[x, y], ...],
  ///  "path": LAYER (when it changed), "plot": {"force_n", "speed_mps", "clearance_m",
  ///  "round_trip_ms"}, "events": [{"kind", "text", "t"}]}; a "scene" message instead when the
  /// tree has come since the last scene.
  nlohmann::json next();
  const session::Session& session() const { return *session_; }

  /// Trail points closer than this to the last kept are not sent.
  static constexpr double kTrailStepM = 0.02;

 private:
  std::shared_ptr<session::Session> session_;
  std::uint64_t event_cursor_ = 0;
  bool had_tree_ = false;
  planning::NodeId sent_path_ = planning::kNoNode;
  bool path_sent_ = false;
  bool has_trail_point_ = false;
  geometry::Pose2 last_trail_;
};

}  // namespace conav::http
