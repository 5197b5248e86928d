#include "clients/robot/laser_link.h"

#include <chrono>
#include <cstdio>

#include "clients/common/connection.h"

namespace conav::clients {

LaserLinkCounts relay_scans(devices::dds::DdsLaserScanner& laser, SensedObstacles& sensed,
                            const std::function<std::optional<geometry::Pose2>()>& robot_in_map,
                            v1::CoNav::Stub& stub, const std::string& session,
                            const std::string& token, const std::atomic<bool>& stop) {
  using namespace std::chrono_literals;
  LaserLinkCounts counts;
  std::uint64_t seq = 0;
  bool failing = false;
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
    const v1::UpdateObstaclesRequest req = sensed.update(scan->scan, *pose, stamp_s);
    grpc::ClientContext ctx;
    authorize(ctx, session, token);
    // A sensed set is stale one scan later: no point waiting longer than a scan or two.
    ctx.set_deadline(std::chrono::system_clock::now() + 250ms);
    v1::UpdateObstaclesResponse resp;
    const grpc::Status s = stub.UpdateObstacles(&ctx, req, &resp);
    if (s.ok()) {
      ++counts.sent;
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
  return counts;
}

LaserLinkCounts relay_laser(devices::dds::DdsLaserScanner& laser, const geometry::Pose2& laser_pose,
                            devices::RobotBase& base, const BaseHold& hold,
                            const geometry::Pose2& origin,
                            const std::shared_ptr<grpc::Channel>& channel,
                            const std::string& session, const std::string& token,
                            const std::atomic<bool>& stop) {
  SensedObstacles sensed(laser_pose);
  auto stub = v1::CoNav::NewStub(channel);
  return relay_scans(
      laser, sensed,
      [&]() -> std::optional<geometry::Pose2> {
        const auto odom = base.latest_odometry();
        if (!odom || !hold.fresh(Clock::now(), odom->stamp)) return std::nullopt;
        return odom_to_map(origin, odom->pose);
      },
      *stub, session, token, stop);
}

void print_laser_counts(const LaserLinkCounts& c, devices::dds::DdsLaserScanner& laser) {
  std::printf(
      "conav-robot: laser: %llu scans sent as sensed obstacles (%llu accepted, %llu "
      "failed), %llu skipped for stale odometry, %llu refused as malformed\n",
      static_cast<unsigned long long>(c.scans), static_cast<unsigned long long>(c.sent),
      static_cast<unsigned long long>(c.failed), static_cast<unsigned long long>(c.skipped),
      static_cast<unsigned long long>(laser.rejected()));
}

}  // namespace conav::clients
