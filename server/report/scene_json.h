#pragma once

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "server/core/geometry/pose2.h"
#include "server/report/scene_svg.h"

namespace conav::report {

/// What moves in a session's picture: the robot and the vectors of the last guidance step.
struct LiveView {
  geometry::Pose2 robot;
  std::optional<Eigen::Vector2d> temp_goal;
  Eigen::Vector2d u_ref_mps = Eigen::Vector2d::Zero();
  Eigen::Vector2d u_clf_mps = Eigen::Vector2d::Zero();
  Eigen::Vector2d u_cbf_mps = Eigen::Vector2d::Zero();
  Eigen::Vector2d force_n = Eigen::Vector2d::Zero();
  std::vector<geometry::Circle> dynamic;  ///< Given through UpdateObstacles.
  std::vector<geometry::Circle> sensed;   ///< The robot's own sensors'.
};

/// How the vectors are drawn from the robot: a velocity as where it goes in this long, a
/// force at this many metres per newton.
inline constexpr double kVelocityDrawS = 1.0;
inline constexpr double kForceDrawMPerN = 0.1;
/// The robot's drawn radius (the study's robot).
inline constexpr double kRobotDrawRadiusM = 0.2;

/// A drawing, in world coordinates, that both the operator page (in JavaScript) and
/// scene_svg() (here) render the same simple way, so the drawing rules live only in this
/// file. JSON:
///   {"bounds": [x_min, y_min, x_max, y_max], "px_per_m": S, "margin_px": M,
///    "layers": [{"id": "...", "items": [ITEM, ...]}, ...]}
/// ITEM: {"shape": "rect"|"circle"|"dot"|"polyline"|"paths"|"line"|"cross",
///        "id": "...", "class": "...", "attrs": {SVG attribute: value}, "data": {...}} and
///   rect: "b": [x_min, y_min, x_max, y_max]; circle: "c": [x, y], "r": metres;
///   dot: "c", "r_px": pixels; polyline: "points": [[x, y], ...]; paths: "paths": [polyline,
///   ...] (drawn as one <path>: the tree); line: "a", "b" ([x, y] each); cross: "c", "size_px";
///   image: "corner": [x, y], "size": [w, h] (m), "yaw" (rad, about the corner), "href" (a
///   data: URI; the grid of a grid map, id "grid", first in the "map" layer).
/// "data" becomes data-* attributes (the robot's carries its pose: data-x, data-y, data-theta).
/// Layer ids: "map", "tree", "path", "trail", "marks" (scene_drawing); "live" (live_layer).
/// Item ids and classes are documented in the README ("Operator page").
nlohmann::json scene_drawing(const Scene& scene);
/// The layer that changes at every update: the robot (id "robot", and "robot-heading"), the
/// temp goal ("temp-goal"), the vectors (class "vector"; ids "vector-u-ref", "vector-u-clf",
/// "vector-u-cbf", "vector-force"), dynamic and sensed obstacles (classes
/// "dynamic-obstacle", "sensed-obstacle").
nlohmann::json live_layer(const LiveView& live);
/// The suggested path's layer ("path"), alone: sent again whenever the path changes.
nlohmann::json path_layer(const std::vector<geometry::Pose2>& path);
/// The robot's track's layer ("trail").
nlohmann::json trail_layer(const std::vector<geometry::Pose2>& track);

/// Renders a drawing (scene_drawing's, with any layers added) as an SVG document.
std::string render_svg(const nlohmann::json& drawing);

}  // namespace conav::report
