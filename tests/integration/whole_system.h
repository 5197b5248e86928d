#pragma once

#include <string>
#include <vector>

namespace conav::testing {

/// How the robot and the stylus are attached in a whole-system run.
struct Wiring {
  bool dds_robot = false;      ///< conav-sim-robot <-DDS-> conav-robot, else an in-process base.
  bool twist_stamped = false;  ///< With dds_robot: TwistStamped on /cmd_vel, both sides.
  /// With dds_robot: odometry that drifts (3 cm and 0.02 rad a metre) and the pose from TF
  /// (conav-sim-robot --publish-tf, conav-robot --pose-source tf).
  bool drift_and_tf = false;
  bool udp_stylus = false;  ///< conav-sim-haptic <-UDP-> conav-station, else in-process.
  bool dds_stylus = false;  ///< conav-sim-haptic <-DDS-> conav-station.
  int junk_datagrams = 0;   ///< Sent to the station's UDP port before the device starts.
  /// When set, the station reaches the server through conav-relay with these arguments
  /// (besides --listen and --target).
  std::vector<std::string> relay_args;
  bool use_relay = false;
  std::string robot_drive_log;  ///< conav-robot --drive-log, when set.
  int timeout_s = 90;           ///< The longest the run may take to reach the goal.
  /// A building instead of the default scenario: the session's map (a map_server YAML, or
  /// the --map format), conav-sim-robot's world (its laser on /scan, its grid on /map) and
  /// conav-robot's laser and map (--scan-topic, --map-topic); with start and goal (x,y,theta).
  /// With dds_robot only.
  std::string world, start, goal;
  std::string session_flags;    ///< More conav-ctl create-session flags.
  std::string server_config;    ///< Settings the server starts from (recording.dir is added).
  double kidnap_after_m = 0.0;  ///< With drift_and_tf: conav-sim-robot --kidnap-after-m.
};

/// What a whole-system run saw.
struct WholeSystemRun {
  bool at_goal = false;
  /// The robot's edge (0.2 m) to the nearest obstacle's, over every robot state the session's
  /// recording holds, against the recorded map.
  double min_clearance_m = 1e9;
  double seconds_to_goal = 0.0;              ///< From the station's start to the at-goal snapshot.
  std::vector<std::string> station_lines;    ///< Its stdout, after the goal.
  std::vector<std::string> relay_lines;      ///< conav-relay's stdout.
  std::vector<std::string> sim_robot_lines;  ///< conav-sim-robot's stdout, at its exit.
  std::vector<std::string> robot_lines;      ///< conav-robot's stdout, at its exit.
  std::vector<std::string> events;           ///< The session's events, as Watch said them.
};

/// Runs server, robot and station (and the device processes and the relay the wiring asks
/// for) until the station reports the goal, watching the session's snapshots.
WholeSystemRun run_whole_system(const Wiring& wiring);

}  // namespace conav::testing
