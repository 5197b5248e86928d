#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

#include "server/mcap/mcap_writer.h"
#include "server/mcap/recording_topics.h"

namespace conav::mcap {

/// How a recording is written (README, "Recordings"): `conav` keeps conav's own messages as
/// protobuf channels; `ros2` writes what rosbag2 writes, so that `ros2 bag info` and
/// `ros2 bag play` take the file (ros2_profile_writer.h).
enum class Profile { kConav, kRos2 };

struct RecordingOptions {
  Profile profile = Profile::kConav;
  /// ros2: /cmd_vel as geometry_msgs/msg/TwistStamped (what a Jazzy diff_drive_controller
  /// takes, conav-robot --cmd-vel-type twist-stamped) instead of Twist.
  bool cmd_vel_stamped = false;
  std::string ros_distro = "jazzy";  ///< ros2: the rosbag2 record's ROS_DISTRO.
};

/// "conav" or "ros2". @throws std::invalid_argument naming the value otherwise.
Profile profile_named(std::string_view name);

/// One session's recording file. Takes conav's messages, each on its topic, in log-time
/// order, and writes them in its profile. Not thread-safe: one writer thread owns it.
class RecordingWriter {
 public:
  virtual ~RecordingWriter() = default;
  /// `data`: the topic's conav.v1 message, serialized (recording_topics.h).
  /// @throws std::runtime_error when the file cannot be written, or (ros2) the message does
  ///   not decode.
  virtual void write(Topic topic, std::uint64_t log_ns, std::string_view data) = 0;
  /// Finishes the file. @throws std::runtime_error.
  virtual void close() = 0;
  virtual std::uint64_t bytes_written() const = 0;
};

/// Creates `path` and writes the file's header, its channels and the `conav.session`
/// metadata (`session`: session_id, map_id, start, goal, d_safe_m2, goal_tolerance_m,
/// replica, as the recorder fills it).
/// @throws std::runtime_error naming the path when it cannot be created.
std::unique_ptr<RecordingWriter> open_recording(const std::string& path,
                                                const RecordingOptions& options,
                                                const StringMap& session);

}  // namespace conav::mcap
