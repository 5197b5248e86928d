#pragma once

#include <map>
#include <vector>

#include "conav/v1/conav.pb.h"
#include "server/mcap/recording_writer.h"
#include "server/mcap/ros2_messages.h"

namespace conav::mcap {

/// The ROS 2 topics of a `ros2`-profile recording and where each comes from.
inline constexpr const char* kRos2OdomTopic = "/odom";  ///< RobotState
inline constexpr const char* kRos2TfTopic = "/tf";      ///< RobotState: map -> base_link; scans'
inline constexpr const char* kRos2CmdVelTopic = "/cmd_vel";             ///< DriveCommand
inline constexpr const char* kRos2ForceTopic = "/conav/force";          ///< GuidanceReply.force_n
inline constexpr const char* kRos2PilotTopic = "/conav/pilot";          ///< PilotCommand: u_ref
inline constexpr const char* kRos2PathTopic = "/conav/path";            ///< the suggested path
inline constexpr const char* kRos2TreeTopic = "/conav/tree";            ///< the tree, LINE_LIST
inline constexpr const char* kRos2ObstaclesTopic = "/conav/obstacles";  ///< map, given, sensed
inline constexpr const char* kRos2MapTopic = "/map";  ///< the grid, when there is one
/// LaserScan, when the robot sends scans; each with map -> laser on /tf at its stamp.
inline constexpr const char* kRos2ScanTopic = "/scan";
/// The camera's frames, as image_transport's compressed publisher names them.
inline constexpr const char* kRos2CameraTopic = "/camera/image_raw/compressed";
inline constexpr const char* kRos2CameraFrame = "camera";
/// The frames: the map's, and the robot's (base_link, as REP 105 names it).
inline constexpr const char* kRos2MapFrame = "map";
inline constexpr const char* kRos2BaseFrame = "base_link";
inline constexpr const char* kRos2LaserFrame = "laser";  ///< A scan's: map -> laser.
/// /conav/obstacles' namespaces: the map's bounds (LINE_STRIP) and its circles, the
/// obstacles given to the session and those its robot senses (CYLINDERs).
inline constexpr const char* kBoundsNs = "bounds";
inline constexpr const char* kMapNs = "map";
inline constexpr const char* kGivenNs = "given";
inline constexpr const char* kSensedNs = "sensed";

/// A `ros2`-profile recording: what rosbag2's MCAP storage plugin writes, so that
/// `ros2 bag info` / `ros2 bag play` take it. Header profile `ros2`; every channel
/// `message_encoding: cdr` with a `ros2msg` schema (ros2_schemas.h) and rosbag2's
/// `offered_qos_profiles` and `topic_type_hash` metadata; at close the `rosbag2` metadata
/// record (`serialized_metadata`: the bag's metadata as rosbag2's YAML, version 9, and
/// `ROS_DISTRO`). Channels appear with their first message (/map only with a grid map, /scan
/// only when the robot sends scans).
/// Session snapshots have no ROS counterpart and are left out; replay() reads the rest back.
class Ros2ProfileWriter final : public RecordingWriter {
 public:
  Ros2ProfileWriter(const std::string& path, const RecordingOptions& options,
                    const StringMap& session);
  void write(Topic topic, std::uint64_t log_ns, std::string_view data) override;
  void close() override;
  std::uint64_t bytes_written() const override { return writer_.bytes_written(); }

 private:
  struct Channel {
    std::uint16_t id = 0;
    std::string type;
    std::uint64_t count = 0;
  };
  void out(const char* topic, const char* type, std::uint64_t log_ns, const std::string& cdr);
  void write_obstacles(std::uint64_t log_ns);

  const RecordingOptions options_;
  McapWriter writer_;
  std::string path_;
  std::map<std::string, std::uint16_t> schemas_;
  std::map<std::string, Channel> channels_;
  std::uint64_t first_ns_ = 0, last_ns_ = 0, messages_ = 0;
  // What /conav/obstacles shows, each set as last given.
  v1::Map map_;
  std::vector<v1::DynamicObstacle> given_, sensed_;
};

}  // namespace conav::mcap
