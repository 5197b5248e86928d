#include "clients/robot/laser_link.h"

#include <chrono>
#include <cstdio>
#include <stdexcept>

#include "clients/common/connection.h"
#include "clients/common/map_transfer.h"
#include "devices/dds/ros2_conversions.h"
#include "proto/convert/scan_wire.h"
#include "proto/convert/wire_error.h"
#include "proto/convert/wire_limits.h"

namespace conav::clients {

// Every scan the laser takes fits the wire: a scan never costs its update its sensed set.
static_assert(devices::dds::kMaxScanBeams <= convert::kMaxScanRanges);

LaserLinkCounts relay_scans(devices::dds::DdsLaserScanner& laser, SensedObstacles& sensed,
                            const std::function<std::optional<geometry::Pose2>()>& robot_in_map,
                            v1::CoNav::Stub& stub, const std::string& session,
                            const std::string& token, double scan_hz,
                            const std::atomic<bool>& stop) {
  using namespace std::chrono_literals;
  LaserLinkCounts counts;
  std::uint64_t seq = 0;
  bool failing = false;
  std::optional<devices::DeviceTime> scan_shown;  // When a scan last went with its update.
  bool scan_refused = false;
  while (!stop) {
    const auto scan = laser.wait_newer(seq, 200ms);
    if (!scan) continue;
    seq = scan->seq;
    const auto pose = robot_in_map();
    if (!pose) {
      ++counts.skipped;
      continue;
    }
    ++counts.scans;
    const double stamp_s = std::chrono::duration<double>(scan->received.time_since_epoch()).count();
    v1::UpdateObstaclesRequest req = sensed.update(scan->scan, *pose, stamp_s);
    if (scan_hz > 0 &&
        (!scan_shown ||
         std::chrono::duration<double>(scan->received - *scan_shown).count() >= 1.0 / scan_hz)) {
      const double unix_s =
          std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch())
              .count();
      v1::LaserScan shown = convert::to_proto(scan->scan, sensed.laser_in_map(*pose), unix_s);
      try {
        // The server's own check: a scan it would refuse would take the sensed set with it.
        convert::check(shown);
        *req.mutable_scan() = std::move(shown);
      } catch (const convert::WireError& e) {
        if (!scan_refused)
          std::printf("conav-robot: laser: scans not shown to the server: %s\n", e.what());
        scan_refused = true;
      }
      scan_shown = scan->received;
    }
    grpc::ClientContext ctx;
    authorize(ctx, session, token);
    // A sensed set is stale one scan later: no point waiting longer than a scan or two.
    ctx.set_deadline(std::chrono::system_clock::now() + 250ms);
    v1::UpdateObstaclesResponse resp;
    const grpc::Status s = stub.UpdateObstacles(&ctx, req, &resp);
    if (s.ok()) {
      ++counts.sent;
      counts.circles += static_cast<std::uint64_t>(req.obstacles_size());
      counts.as_map += resp.dropped_as_map();
      counts.scans_shown += req.has_scan();
      if (failing) std::printf("conav-robot: laser: sensed obstacles reach the server again\n");
      failing = false;
    } else {
      ++counts.failed;
      if (!failing) {
        std::printf("conav-robot: laser: sensed obstacles not delivered: %s\n",
                    describe(s).c_str());
      }
      failing = true;
    }
    std::fflush(stdout);
  }
  counts.masked = sensed.masked();
  return counts;
}

std::shared_ptr<const geometry::DistanceField> session_grid(v1::CoNav::Stub& stub,
                                                            const std::string& session,
                                                            const std::string& token) {
  try {
    grpc::ClientContext info_ctx;
    authorize(info_ctx, session, token);
    v1::GetSessionRequest req;
    req.set_session_id(session);
    v1::SessionInfo info;
    const grpc::Status s = stub.GetSession(&info_ctx, req, &info);
    if (!s.ok()) throw std::runtime_error(describe(s));
    grpc::ClientContext map_ctx;
    authorize(map_ctx, session, token);
    const geometry::Map map = download_map(stub, map_ctx, info.map_id());
    if (!map.grid) return nullptr;
    const geometry::OccupancyGrid& g = map.grid->grid();
    std::printf(
        "conav-robot: laser: the returns on map %s's walls (%u x %u cells) are the map's own\n",
        info.map_id().c_str(), g.width, g.height);
    std::fflush(stdout);
    return map.grid;
  } catch (const std::exception& e) {
    // The server still drops circles centred on the map's walls; only the mask is missing.
    std::printf(
        "conav-robot: laser: the session's map could not be had (%s): its walls may "
        "come back as sensed obstacles\n",
        e.what());
    std::fflush(stdout);
    return nullptr;
  }
}

LaserLinkCounts relay_laser(devices::dds::DdsLaserScanner& laser, const geometry::Pose2& laser_pose,
                            devices::RobotBase& base, const BaseHold& hold,
                            const geometry::Pose2& origin,
                            const std::shared_ptr<grpc::Channel>& channel,
                            const std::string& session, const std::string& token, double scan_hz,
                            const std::atomic<bool>& stop) {
  SensedObstacles sensed(laser_pose);
  auto stub = v1::CoNav::NewStub(channel);
  sensed.set_map(session_grid(*stub, session, token));
  std::uint64_t relocalizations = 0;
  return relay_scans(
      laser, sensed,
      [&]() -> std::optional<geometry::Pose2> {
        const auto odom = base.latest_odometry();
        if (!odom || !hold.fresh(Clock::now(), odom->stamp)) return std::nullopt;
        if (odom->relocalizations != relocalizations) {
          // Every obstacle jumps with the pose: not a motion to give them velocities for.
          relocalizations = odom->relocalizations;
          sensed.relocalized();
        }
        return odom_to_map(origin, odom->pose);
      },
      *stub, session, token, scan_hz, stop);
}

void print_laser_counts(const LaserLinkCounts& c, devices::dds::DdsLaserScanner& laser) {
  std::printf(
      "conav-robot: laser: %llu scans sent as sensed obstacles (%llu accepted, %llu "
      "failed), %llu skipped for stale odometry, %llu refused as malformed; %llu circles, "
      "%llu of them the map's own; %llu returns on the map's walls; %llu scans shown to the "
      "server\n",
      static_cast<unsigned long long>(c.scans), static_cast<unsigned long long>(c.sent),
      static_cast<unsigned long long>(c.failed), static_cast<unsigned long long>(c.skipped),
      static_cast<unsigned long long>(laser.rejected()), static_cast<unsigned long long>(c.circles),
      static_cast<unsigned long long>(c.as_map), static_cast<unsigned long long>(c.masked),
      static_cast<unsigned long long>(c.scans_shown));
}

}  // namespace conav::clients
