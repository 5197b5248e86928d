#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "clients/common/sensed_obstacles.h"
#include "clients/robot/base_hold.h"
#include "conav/v1/conav.grpc.pb.h"
#include "devices/api/robot_base.h"
#include "devices/dds/dds_laser_scanner.h"

namespace conav::clients {

/// What the laser link did, for conav-robot's closing line.
struct LaserLinkCounts {
  std::uint64_t scans = 0;        ///< Scans turned into an update.
  std::uint64_t skipped = 0;      ///< Scans dropped for want of fresh odometry to place them.
  std::uint64_t sent = 0;         ///< Updates the server accepted.
  std::uint64_t failed = 0;       ///< Updates that failed (server gone, deadline).
  std::uint64_t circles = 0;      ///< Circles sent in accepted updates.
  std::uint64_t as_map = 0;       ///< Of those, how many the server dropped as the map's own.
  std::uint64_t masked = 0;       ///< Returns masked as the map's walls (SensedObstacles::set_map).
  std::uint64_t scans_shown = 0;  ///< Accepted updates that carried their scan.
};

/// Sends each new scan to the session as its sensed obstacles, at the laser's rate, until
/// `stop` (run it on a thread of its own: a slow UpdateObstacles never holds the odometry
/// stream). A scan is placed with the robot's pose at its arrival (`robot_in_map`, nothing when
/// the odometry is stale, and then the scan is skipped: the server's sensed set expires on its
/// own). At most `scan_hz` times a second (0: never) the update carries the scan itself,
/// placed in the map, for the server to show and record. A failure is printed once per
/// episode, as is the recovery.
LaserLinkCounts relay_scans(devices::dds::DdsLaserScanner& laser, SensedObstacles& sensed,
                            const std::function<std::optional<geometry::Pose2>()>& robot_in_map,
                            v1::CoNav::Stub& stub, const std::string& session,
                            const std::string& token, double scan_hz,
                            const std::atomic<bool>& stop);

/// The grid of the session's map (GetSession, then GetMapParts with the session's token), or
/// null when the map has none or cannot be had (said in one line).
std::shared_ptr<const geometry::DistanceField> session_grid(v1::CoNav::Stub& stub,
                                                            const std::string& session,
                                                            const std::string& token);

/// relay_scans() as conav-robot runs it: the returns on the session's map's walls masked, the
/// laser mounted at `laser_pose` on the base, the robot placed by the base's odometry from `origin`
/// while `hold` finds it fresh.
LaserLinkCounts relay_laser(devices::dds::DdsLaserScanner& laser, const geometry::Pose2& laser_pose,
                            devices::RobotBase& base, const BaseHold& hold,
                            const geometry::Pose2& origin,
                            const std::shared_ptr<grpc::Channel>& channel,
                            const std::string& session, const std::string& token, double scan_hz,
                            const std::atomic<bool>& stop);

/// conav-robot's closing line about the laser.
void print_laser_counts(const LaserLinkCounts& counts, devices::dds::DdsLaserScanner& laser);

}  // namespace conav::clients
