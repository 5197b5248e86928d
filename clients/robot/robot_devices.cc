#include "clients/robot/robot_devices.h"

#include <cstdio>
#include <stdexcept>

#include "devices/dds/ros2_entities.h"

namespace conav::clients {

void RobotDevices::report_refused() const {
  if (dds == nullptr) return;
  std::printf("conav-robot: odometry samples refused (non-finite or degenerate) %llu\n",
              static_cast<unsigned long long>(dds->rejected()));
  std::fflush(stdout);
}

std::optional<Clock::time_point> RobotDevices::odometry_stamp() const {
  if (sim != nullptr) return Clock::now();
  const auto odom = base->latest_odometry();
  return odom ? std::optional(odom->stamp) : std::nullopt;
}

void RobotDevices::tick() {
  if (sim != nullptr) sim->step(std::chrono::duration<double>(period()).count(), Clock::now());
  if (dds != nullptr && dds->rejected() > 0 && Clock::now() >= next_report_) {
    report_refused();
    next_report_ = Clock::now() + std::chrono::seconds(10);
  }
}

RobotDevices open_robot_devices(const RobotOptions& o, const geometry::Pose2& laser_pose) {
  RobotDevices d;
  if (o.pose_source == "tf" && o.base_kind != "dds") {
    throw std::runtime_error("--pose-source tf needs --base dds (TF comes over ROS 2 topics)");
  }
  if (o.base_kind == "dds") {
    devices::dds::DdsRobotBase::Options bo;
    bo.odom_topic = o.odom_topic;
    bo.cmd_vel_topic = o.cmd_vel_topic;
    bo.cmd_vel_type = o.cmd_vel_type == "twist-stamped" ? devices::dds::CmdVelType::kTwistStamped
                                                        : devices::dds::CmdVelType::kTwist;
    bo.base_frame = o.base_frame;
    auto base = std::make_unique<devices::dds::DdsRobotBase>(bo);
    d.dds = base.get();
    d.base = std::move(base);
    if (o.pose_source == "tf") {
      auto tf = std::make_unique<devices::dds::DdsTfListener>(
          devices::dds::DdsTfListener::Frames{o.map_frame, o.odom_frame, o.base_frame});
      auto localized = std::make_unique<devices::dds::TfLocalizedBase>(
          std::move(d.base), std::move(tf), std::chrono::milliseconds(o.map_tf_timeout_ms),
          [map = o.map_frame, odom = o.odom_frame](double m, double rad) {
            std::printf("conav-robot: relocalized: %s -> %s moved %.2f m, %.2f rad\n", map.c_str(),
                        odom.c_str(), m, rad);
            std::fflush(stdout);
          });
      d.tf = localized.get();
      d.base = std::move(localized);
      std::printf("conav-robot: pose from TF: %s -> %s -> %s\n", o.map_frame.c_str(),
                  o.odom_frame.c_str(), o.base_frame.c_str());
    }
    if (!o.scan_topic.empty()) {
      d.laser = std::make_unique<devices::dds::DdsLaserScanner>(o.scan_topic);
      std::printf("conav-robot: laser on %s at %.3f,%.3f,%.3f on the base\n",
                  devices::dds::dds_topic_name(o.scan_topic).c_str(), laser_pose.x, laser_pose.y,
                  laser_pose.theta);
    }
    return d;
  }
  // The simulated base's odometry starts at its odom frame's origin, as a LIMO's does.
  auto base = std::make_unique<devices::SimRobotBase>(geometry::Pose2{0, 0, 0},
                                                      devices::SimRobotBase::Limits{1.0, 2.5});
  d.sim = base.get();
  d.base = std::move(base);
  return d;
}

}  // namespace conav::clients
