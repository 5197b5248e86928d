#include "clients/robot/robot_options.h"

namespace conav::clients {

void add_robot_flags(CLI::App& app, RobotOptions& o) {
  add_connection_flags(app, o.connection);
  app.add_option("--session", o.session, "Session id")->required();
  app.add_option("--token", o.token, "Session token")->required();
  app.add_option("--base", o.base_kind, "Base: sim (in-process) or dds (ROS 2 topics)")
      ->capture_default_str()
      ->check(CLI::IsMember({"sim", "dds"}));
  app.add_option("--odom-topic", o.odom_topic, "With --base dds: nav_msgs/Odometry topic")
      ->capture_default_str();
  app.add_option("--cmd-vel-topic", o.cmd_vel_topic,
                 "With --base dds: geometry_msgs/Twist (or TwistStamped) topic")
      ->capture_default_str();
  app.add_option("--cmd-vel-type", o.cmd_vel_type,
                 "With --base dds: twist, or twist-stamped (geometry_msgs/TwistStamped stamped "
                 "now on the robot's clock in --base-frame, as Jazzy's diff_drive_controller "
                 "wants)")
      ->capture_default_str()
      ->check(CLI::IsMember({"twist", "twist-stamped"}));
  app.add_option("--base-frame", o.base_frame, "The robot's body frame")->capture_default_str();
  app.add_option("--pose-source", o.pose_source,
                 "With --base dds: odom (the odometry through --odom-origin), or tf (map -> "
                 "base_link from /tf and /tf_static, as localization publishes it: REP 105)")
      ->capture_default_str()
      ->check(CLI::IsMember({"odom", "tf"}));
  app.add_option("--map-frame", o.map_frame, "With --pose-source tf: the map frame")
      ->capture_default_str();
  app.add_option("--odom-frame", o.odom_frame, "With --pose-source tf: the odometry frame")
      ->capture_default_str();
  app.add_option("--map-tf-timeout-ms", o.map_tf_timeout_ms,
                 "With --pose-source tf: map -> odom older than this and the pose is stale "
                 "(odom -> base_link: --odom-timeout-ms)")
      ->capture_default_str()
      ->check(CLI::Range(10, 60000));
  app.add_option(
      "--odom-origin", o.origin_text,
      "Pose x,y,theta of the base's odom frame in the map; default: the session's start");
  app.add_option("--deadman-ms", o.deadman_ms, "Zero twist when no fresh command for this long")
      ->capture_default_str()
      ->check(CLI::Range(10, 10000));
  app.add_option("--odom-timeout-ms", o.odom_timeout_ms,
                 "Odometry older than this is not forwarded, and the base is stopped")
      ->capture_default_str()
      ->check(CLI::Range(10, 10000));
  app.add_option("--rate-hz", o.rate_hz, "Odometry rate")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000));
  app.add_option("--scan-topic", o.scan_topic,
                 "With --base dds: sensor_msgs/LaserScan topic whose obstacles go to the session "
                 "as sensed ones; empty: no laser")
      ->capture_default_str();
  app.add_option("--laser-pose", o.laser_pose_text,
                 "The laser's mounting pose x,y,theta on the base (m, m, rad)")
      ->capture_default_str();
  app.add_option("--scan-to-server-hz", o.scan_to_server_hz,
                 "With --scan-topic: at most this many scans a second go to the server with "
                 "their sensed obstacles, for Foxglove and recordings to show (0: none)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 100.0));
  app.add_option("--camera-topic", o.camera_topic,
                 "A camera's sensor_msgs/CompressedImage topic (image_transport's compressed, "
                 "e.g. /camera/image_raw/compressed) whose frames go to the session, latest "
                 "wins; empty: none");
  app.add_option("--camera-max-fps", o.camera_max_fps, "At most this many camera frames a second")
      ->capture_default_str()
      ->check(CLI::Range(0.1, 30.0));
  app.add_option("--camera-max-kbps", o.camera_max_kbps,
                 "At most this much of the link for the camera (kbit/s); a frame that does "
                 "not fit now is skipped, never queued")
      ->capture_default_str()
      ->check(CLI::Range(8.0, 1e6));
  app.add_option("--map-topic", o.map_topic,
                 "Upload each nav_msgs/OccupancyGrid on this topic (map_server's or SLAM's /map) "
                 "as a map, with --api-key; empty: none");
  app.add_option("--drive-log", o.drive_log_path,
                 "Write every drive command received here, a JSON object a line (t_s on the "
                 "steady clock, the twist, pilot_stale, and the pilot command's seq and stamp, "
                 "the replica that sent it)");
}

}  // namespace conav::clients
