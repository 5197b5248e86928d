#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "server/core/geometry/distance_field.h"
#include "server/core/geometry/map.h"
#include "server/core/geometry/pose2.h"
#include "server/core/guidance/guidance_params.h"
#include "server/core/guidance/obstacle.h"
#include "server/core/planning/planner_params.h"
#include "server/core/planning/tree.h"

namespace conav::session {

enum class SessionState { kPlanning, kReady, kFailed, kAtGoal };
std::string_view to_string(SessionState state);
/// @throws std::invalid_argument for a name to_string() never gives.
SessionState parse_session_state(std::string_view name);

/// Everything a session store keeps of one session: what it takes to build the session again
/// in another process (or after a restart) with the same credentials, tree and path. Tokens
/// only as their SHA-256 (hex). The sensed obstacles are not here: they expire within half a
/// second and the robot's laser reports them again.
struct SessionRecord {
  std::string id;
  std::string token_hash;  ///< SHA-256 of the session token, lowercase hex.
  std::string watch_hash;  ///< SHA-256 of the watch token.
  std::string owner;       ///< The API key's name that created it.
  std::string map_id;
  geometry::Map map;  ///< The session's own copy: an uploaded map may be deleted meanwhile.
  geometry::Pose2 start;
  geometry::Pose2 goal;
  /// The start the shared tree was grown toward (another session's, when it joined one): the
  /// planner is deterministic in it, the map, the goal and the parameters.
  geometry::Pose2 tree_start;
  planning::PlannerParams planner;
  guidance::GuidanceParams guidance;
  SessionState state = SessionState::kPlanning;
  std::string failure;
  planning::NodeId path_id = planning::kNoNode;  ///< The suggested path's first node.
  geometry::Pose2 robot_pose;
  std::vector<std::pair<std::uint32_t, guidance::MovingCircle>> obstacles;  ///< The dynamic set.
  /// Since when no stream has been attached (Unix time, s); 0 while one is.
  double idle_since_unix_s = 0.0;
  double written_unix_s = 0.0;  ///< When the record was taken (Unix time, s).
  std::string written_by;       ///< The replica that wrote it (empty: a single server).
  std::size_t tree_nodes = 0;   ///< For lists: the tree's size when written (0: none yet).
  bool record = false;          ///< Asked to be recorded (CreateSession's `record`).
};

/// An uploaded map as the store keeps it.
struct MapRecord {
  std::string id;
  std::string name;
  std::string owner;
  geometry::Map map;
};

/// A grid as a record names it: its cells are kept once, apart, under `id` (grid_id.h), however
/// many maps and sessions use it.
struct GridRef {
  std::string id;
  std::uint32_t width = 0, height = 0;
  double resolution_m = 0.0;
  geometry::Pose2 origin;
  bool unknown_free = false;
};
/// Where a reader finds the grids records name (the store's grids table).
/// @throws std::invalid_argument when it has no grid `ref.id` or its cells do not fit `ref`.
using GridSource =
    std::function<std::shared_ptr<const geometry::DistanceField>(const GridRef& ref)>;

/// The records as JSON text (doubles round-trip exactly: the tree is regrown from them).
/// Carries `schema`, the record layout's version, so a later layout can read an older one. A
/// map's grid is written as its GridRef.
std::string to_json(const SessionRecord& record);
std::string to_json(const MapRecord& record);
/// @throws std::invalid_argument naming what is missing or malformed, or a grid `grids`
///   cannot give (no `grids`: any grid).
SessionRecord session_record_from_json(std::string_view text, const GridSource& grids = {});
MapRecord map_record_from_json(std::string_view text, const GridSource& grids = {});

/// The record layout's version (the `schema` key).
inline constexpr int kRecordSchema = 1;

}  // namespace conav::session
