#include "devices/dds/dds_camera.h"

#include "devices/dds/ros2_entities.h"
#include "ros2_messages.h"

namespace conav::devices::dds {

DdsCamera::DdsCamera(const std::string& topic, std::size_t max_bytes, dds_domainid_t domain)
    : max_bytes_(max_bytes) {
  participant_ = checked(dds_create_participant(domain, nullptr, nullptr), "participant");
  reader_ = make_ros_reader(
      participant_,
      make_ros_topic(participant_, &sensor_msgs_msg_dds__CompressedImage__desc, topic), false);
  thread_ = std::thread([this] { poll(); });
}

DdsCamera::~DdsCamera() {
  stop_ = true;
  thread_.join();
  dds_delete(participant_);
}

void DdsCamera::poll() {
  while (!stop_) {
    take_each<sensor_msgs_msg_dds__CompressedImage_>(reader_, [&](const auto& m) {
      const double stamp_s = m.header.stamp.sec + 1e-9 * m.header.stamp.nanosec;
      if (m.data._length == 0 || m.data._length > max_bytes_ || m.header.stamp.sec <= 0 ||
          m.header.stamp.nanosec >= 1'000'000'000u) {
        ++rejected_;
        return;
      }
      CameraImage img;
      img.data = std::make_shared<const std::string>(reinterpret_cast<const char*>(m.data._buffer),
                                                     m.data._length);
      img.format = m.format != nullptr ? m.format : "";
      img.stamp_s = stamp_s;
      img.received = std::chrono::steady_clock::now();
      const std::lock_guard lock(mutex_);
      img.seq = ++accepted_;
      latest_ = std::move(img);
      changed_.notify_all();
    });
    // A 15-30 Hz camera: 2 ms adds at most that to a frame's age.
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
}

std::optional<CameraImage> DdsCamera::wait_newer(std::uint64_t after_seq,
                                                 std::chrono::milliseconds timeout) {
  std::unique_lock lock(mutex_);
  if (!changed_.wait_for(lock, timeout, [&] { return latest_ && latest_->seq > after_seq; })) {
    return std::nullopt;
  }
  return latest_;
}

}  // namespace conav::devices::dds
