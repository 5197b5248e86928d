#pragma once

namespace conav::mcap {

/// The topics a recording has, each a protobuf channel carrying its schema (README,
/// "Recordings").
inline constexpr const char* kPilotCommandTopic = "/pilot/command";
inline constexpr const char* kGuidanceTopic = "/pilot/guidance";
inline constexpr const char* kRobotStateTopic = "/robot/state";
inline constexpr const char* kDriveTopic = "/robot/drive";
inline constexpr const char* kSnapshotTopic = "/session/snapshot";
inline constexpr const char* kObstaclesTopic = "/session/obstacles";
inline constexpr const char* kTreeTopic = "/session/tree";
inline constexpr const char* kPathTopic = "/session/path";
inline constexpr const char* kMapTopic = "/session/map";

}  // namespace conav::mcap
