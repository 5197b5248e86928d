#pragma once

#include <cstdint>
#include <string>

#include "conav/v1/conav.pb.h"
#include "foxglove/FrameTransforms.pb.h"
#include "foxglove/LaserScan.pb.h"
#include "foxglove/PoseInFrame.pb.h"
#include "foxglove/SceneUpdate.pb.h"
#include "server/session/session.h"

namespace conav::foxglove_ws {

// What a session looks like to Foxglove's panels, in its own schemas (package foxglove):
// everything in the frame "map", the robot's frame "SESSION_ID/base_link". Stamps are the
// Unix time of the message, ns.

/// The session's frame for its robot.
std::string base_frame(const session::Session& s);

/// The whole scene: the map's bounds, circles with their safety rings (the CBF's h = 0
/// circle, as the page draws them) and its grid's blocking cells (runs of a row as cubes),
/// start and goal, the tree (faint) once it is there, the suggested path, and what changes:
/// the given and sensed obstacles and the temporary goal. Entities are named
/// "SESSION/map", "SESSION/tree", "SESSION/path" and "SESSION/live" so updates replace them.
foxglove::SceneUpdate full_scene(const session::Session& s, const session::Snapshot& snap,
                                 std::uint64_t stamp_ns);
/// Only the entities that change while a session runs: the path (when `with_path`), the
/// tree (when `with_tree`), and the live entity (obstacles, sensed set, temporary goal).
foxglove::SceneUpdate scene_changes(const session::Session& s, const session::Snapshot& snap,
                                    std::uint64_t stamp_ns, bool with_path, bool with_tree);
/// The live entity alone, serialized: what scene_changes sends when it differs.
std::string live_entity_key(const session::Snapshot& snap);

/// The robot's pose in "map".
foxglove::PoseInFrame robot_pose(const session::Snapshot& snap, std::uint64_t stamp_ns);
/// map -> SESSION/base_link.
foxglove::FrameTransforms robot_transform(const session::Session& s, const session::Snapshot& snap,
                                          std::uint64_t stamp_ns);
/// The force the pilot feels, as an arrow from the robot (1 m per 10 N), entity
/// "SESSION/force"; no arrow while it is zero.
foxglove::SceneUpdate force_arrow(const session::Session& s, const session::Snapshot& snap,
                                  std::uint64_t stamp_ns);

/// A robot's scan in "map", from the laser's pose when the robot had it (so it needs no
/// transform), stamped `stamp_ns` as the endpoint's other messages; a range that is no
/// return (outside the scan's range limits, not finite) is sent as +inf, which Foxglove
/// leaves undrawn.
foxglove::LaserScan laser_scan(const v1::LaserScan& scan, std::uint64_t stamp_ns);

}  // namespace conav::foxglove_ws
