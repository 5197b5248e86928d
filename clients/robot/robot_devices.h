#pragma once

#include <memory>
#include <optional>

#include "clients/common/client_logic.h"
#include "clients/robot/robot_options.h"
#include "devices/api/robot_base.h"
#include "devices/dds/dds_laser_scanner.h"
#include "devices/dds/dds_robot_base.h"
#include "devices/dds/tf_localized_base.h"
#include "devices/sim/sim_robot_base.h"
#include "server/core/geometry/pose2.h"

namespace conav::clients {

/// The base (and laser) conav-robot drives, chosen by --base: which adapter runs is chosen
/// here only.
struct RobotDevices {
  std::unique_ptr<devices::RobotBase> base;
  devices::SimRobotBase* sim = nullptr;                  ///< The base, when simulated in-process.
  devices::dds::DdsRobotBase* dds = nullptr;             ///< The base, when on ROS 2 topics.
  devices::dds::TfLocalizedBase* tf = nullptr;           ///< Its pose from TF (--pose-source tf).
  std::unique_ptr<devices::dds::DdsLaserScanner> laser;  ///< With a dds base and a scan topic.
  /// How often the base is told its twist: cmd_vel's usual 50 Hz on ROS 2, 200 Hz in-process.
  std::chrono::milliseconds period() const { return std::chrono::milliseconds(sim ? 5 : 20); }
  /// A line of the dds base's refused odometry samples; nothing for others.
  void report_refused() const;
  /// When the newest odometry came (a simulated base always knows its pose: now).
  std::optional<Clock::time_point> odometry_stamp() const;
  /// Once per base period, from the base's loop: a simulated base's step; the dds base's
  /// refused samples, every 10 s while there are any.
  void tick();

 private:
  Clock::time_point next_report_{};
};

/// Opens what `o` names (the laser said on stdout with its pose on the base).
/// @throws std::runtime_error when a DDS entity cannot be made.
RobotDevices open_robot_devices(const RobotOptions& o, const geometry::Pose2& laser_pose);

}  // namespace conav::clients
