#include "clients/station/station_options.h"

namespace conav::clients {

void add_station_flags(CLI::App& app, StationOptions& o) {
  add_connection_flags(app, o.connection);
  app.add_option("--session", o.session, "Session id")->required();
  app.add_option("--token", o.token, "Session token")->required();
  app.add_option("--device", o.device.kind, "Device: sim (in-process), udp, or dds (ROS 2 topics)")
      ->capture_default_str()
      ->check(CLI::IsMember({"sim", "udp", "dds"}));
  app.add_option("--pose-topic", o.device.pose_topic, "With --device dds: the stylus's PoseStamped")
      ->capture_default_str();
  app.add_option("--force-topic", o.device.force_topic,
                 "With --device dds: the WrenchStamped to render")
      ->capture_default_str();
  app.add_option("--udp-listen", o.device.udp_listen,
                 "With --device udp: where the device's datagrams come")
      ->capture_default_str();
  app.add_option("--rate-hz", o.rate_hz, "Pilot commands per second, sent whatever the replies do")
      ->capture_default_str()
      ->check(CLI::Range(1, 2000));
  app.add_option("--max-in-flight", o.max_in_flight,
                 "Most commands unanswered at once; past it a tick is skipped (latest wins)")
      ->capture_default_str()
      ->check(CLI::Range(1, 100000));
  app.add_option("--device-hz", o.device_hz,
                 "The simulated device's sample rate (--device sim); force is rendered on each "
                 "sample of any device")
      ->capture_default_str()
      ->check(CLI::Range(10, 5000));
  app.add_option("--max-setpoint-age-ms", o.max_setpoint_age_ms,
                 "A set-point older than this (the age of the robot state behind it) starts the "
                 "force's ramp to zero")
      ->capture_default_str()
      ->check(CLI::Range(1, 600000));
  app.add_option("--ramp-ms", o.ramp_ms, "Length of that ramp")
      ->capture_default_str()
      ->check(CLI::Range(0, 600000));
  app.add_option("--deadband-m", o.mapping.deadband_m, "Stylus deadband")->capture_default_str();
  app.add_option("--max-device-force-n", o.mapping.max_device_force_n,
                 "The most force the device renders (its own limit)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 100.0));
  app.add_flag("--exit-at-goal", o.exit_at_goal, "Exit 0 once the session reports the goal");
  app.add_option("--sim-disagree-at-s", o.disagree_at_s,
                 "With --device sim: the simulated pilot steers sideways, ignoring the force, "
                 "this long after start (0: never)")
      ->check(CLI::Range(0.0, 3600.0));
  app.add_option("--sim-disagree-for-s", o.disagree_for_s, "For this long")
      ->check(CLI::Range(0.0, 3600.0))
      ->capture_default_str();
  app.add_option("--sim-disagree-lateral-m", o.disagree_lateral_m,
                 "How far sideways the stylus goes then (+: left)")
      ->check(CLI::Range(-0.08, 0.08))
      ->capture_default_str();
  app.add_option("--screen-listen", o.screen_listen,
                 "Serve the pilot's screen (the robot's camera and a status line) at HOST:PORT "
                 "(port 0: any free port; the URL is printed at start)");
  app.add_flag("--screen-insecure", o.screen_insecure,
               "Let --screen-listen name an address beyond loopback (anyone who reaches it sees "
               "the camera)");
  app.add_flag("--screen-show-path", o.screen_show_path,
               "Overlay the suggested path on the screen, seen from above (training; the seed's "
               "pilot saw none)");
  app.add_flag("!--no-predict", o.predict,
               "Ask for set-points at the robot's pose now, not one round trip ahead");
}

}  // namespace conav::clients
