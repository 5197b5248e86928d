#pragma once

#include <cstdint>
#include <optional>
#include <string_view>

namespace conav::mcap {

/// The topics a `conav`-profile recording has, each a protobuf channel carrying its schema
/// (README, "Recordings"); a `ros2` recording is written from the same messages
/// (ros2_profile_writer.h).
inline constexpr const char* kPilotCommandTopic = "/pilot/command";
inline constexpr const char* kGuidanceTopic = "/pilot/guidance";
inline constexpr const char* kRobotStateTopic = "/robot/state";
inline constexpr const char* kDriveTopic = "/robot/drive";
inline constexpr const char* kSnapshotTopic = "/session/snapshot";
inline constexpr const char* kObstaclesTopic = "/session/obstacles";
inline constexpr const char* kTreeTopic = "/session/tree";
inline constexpr const char* kPathTopic = "/session/path";
inline constexpr const char* kMapTopic = "/session/map";
inline constexpr const char* kScanTopic = "/robot/scan";
inline constexpr const char* kCameraTopic = "/robot/camera";

/// The same topics as a recording's writer takes them; each carries one conav.v1 message,
/// serialized: PilotCommand, GuidanceReply, RobotState, DriveCommand, SessionSnapshot,
/// UpdateObstaclesRequest, TreeResponse (the tree), TreeResponse (the path), Map, LaserScan, and
/// foxglove.CompressedImage (the camera: Foxglove's own, so it shows it).
enum class Topic : std::uint8_t {
  kPilotCommand,
  kGuidance,
  kRobotState,
  kDrive,
  kSnapshot,
  kObstacles,
  kTree,
  kPath,
  kMap,
  kScan,
  kCamera,
};
inline constexpr std::size_t kTopicCount = 11;
inline constexpr const char* kTopicNames[kTopicCount] = {
    kPilotCommandTopic, kGuidanceTopic,  kRobotStateTopic, kDriveTopic,
    kSnapshotTopic,     kObstaclesTopic, kTreeTopic,       kPathTopic,
    kMapTopic,          kScanTopic,      kCameraTopic};

inline constexpr const char* topic_name(Topic t) { return kTopicNames[static_cast<int>(t)]; }
inline std::optional<Topic> topic_named(std::string_view name) {
  for (std::size_t i = 0; i < kTopicCount; ++i) {
    if (name == kTopicNames[i]) return static_cast<Topic>(i);
  }
  return std::nullopt;
}

}  // namespace conav::mcap
