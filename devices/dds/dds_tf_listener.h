#pragma once

#include <atomic>
#include <cstdint>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include <dds/dds.h>

#include "devices/dds/tf_pose.h"

namespace conav::devices::dds {

/// The two transforms of REP 105 that localization needs, read as tf2 publishes them:
/// tf2_msgs/TFMessage on /tf (best effort reader: matches every publisher) and /tf_static
/// (reliable, transient local: a static transform published before we started still comes).
/// Frame names as tf2 keeps them (a leading '/' ignored). Transforms with non-finite values
/// or a degenerate rotation are refused and counted.
class DdsTfListener {
 public:
  struct Frames {
    std::string map = "map", odom = "odom", base = "base_link";
  };
  /// @throws std::runtime_error with Cyclone's error when the entities cannot be created.
  explicit DdsTfListener(Frames frames, dds_domainid_t domain = DDS_DOMAIN_DEFAULT);
  ~DdsTfListener();
  DdsTfListener(const DdsTfListener&) = delete;
  DdsTfListener& operator=(const DdsTfListener&) = delete;

  std::optional<TimedTransform> map_odom() const;
  std::optional<TimedTransform> odom_base() const;
  std::uint64_t accepted() const { return accepted_; }
  std::uint64_t rejected() const { return rejected_; }

 private:
  void poll();
  template <class Message>
  void take(dds_entity_t reader, bool is_static);

  const Frames frames_;
  dds_entity_t participant_ = 0;
  dds_entity_t tf_reader_ = 0, static_reader_ = 0;
  mutable std::mutex mutex_;
  std::optional<TimedTransform> map_odom_, odom_base_;
  std::atomic<std::uint64_t> accepted_{0}, rejected_{0};
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace conav::devices::dds
