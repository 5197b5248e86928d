#include "devices/dds/dds_laser_scanner.h"

#include "devices/dds/ros2_conversions.h"
#include "devices/dds/ros2_entities.h"
#include "ros2_messages.h"

namespace conav::devices::dds {

DdsLaserScanner::DdsLaserScanner(const std::string& scan_topic, dds_domainid_t domain) {
  participant_ = checked(dds_create_participant(domain, nullptr, nullptr), "participant");
  reader_ = make_ros_reader(
      participant_, make_ros_topic(participant_, &sensor_msgs_msg_dds__LaserScan__desc, scan_topic),
      false);
  thread_ = std::thread([this] { poll(); });
}

DdsLaserScanner::~DdsLaserScanner() {
  stop_ = true;
  thread_.join();
  dds_delete(participant_);
}

void DdsLaserScanner::poll() {
  while (!stop_) {
    take_each<sensor_msgs_msg_dds__LaserScan_>(reader_, [&](const auto& m) {
      auto scan = from_ros(m);
      if (!scan) {
        ++rejected_;
        return;
      }
      const std::lock_guard lock(mutex_);
      latest_ = ReceivedScan{std::move(*scan), std::chrono::steady_clock::now(), ++accepted_};
      changed_.notify_all();
    });
    // A 10-40 Hz laser: 5 ms adds at most that to a scan's age.
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

std::optional<ReceivedScan> DdsLaserScanner::wait_newer(std::uint64_t after_seq,
                                                        std::chrono::milliseconds timeout) {
  std::unique_lock lock(mutex_);
  if (!changed_.wait_for(lock, timeout, [&] { return latest_ && latest_->seq > after_seq; })) {
    return std::nullopt;
  }
  return latest_;
}

}  // namespace conav::devices::dds
