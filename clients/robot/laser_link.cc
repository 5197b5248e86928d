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

}  // namespace conav::clients
