#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "devices/api/haptic_device.h"
#include "devices/udp/udp_datagram.h"

namespace conav::devices::udp {

/// One UDP socket that sends datagrams of one kind and receives the other, on its own
/// Boost.Asio thread: every received datagram goes through a Receiver (malformed, reordered
/// and stale ones are refused and counted; loss is simply a gap in sequence numbers).
class Endpoint {
 public:
  /// Binds `local` ("host:port", port 0 for any); sends to `peer` when given, else to the
  /// address the last accepted datagram came from.
  /// @throws std::runtime_error naming the address when it cannot be bound or resolved.
  Endpoint(const std::string& local, const std::string& peer, Kind receives,
           std::int64_t max_delay_ns);
  ~Endpoint();
  Endpoint(const Endpoint&) = delete;
  Endpoint& operator=(const Endpoint&) = delete;

  std::uint16_t local_port() const;
  /// Sends one datagram (the sequence number and stamp are filled in here).
  void send(Kind kind, const Eigen::Vector3d& payload, bool button);
  /// The latest accepted datagram and when it arrived.
  std::optional<std::pair<Datagram, std::chrono::steady_clock::time_point>> latest() const;
  /// The latest once one arrived after `after`, or nothing after `timeout`.
  std::optional<std::pair<Datagram, std::chrono::steady_clock::time_point>> wait_newer(
      std::chrono::steady_clock::time_point after, std::chrono::milliseconds timeout) const;
  Receiver::Counts counts() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The station's side: a HapticDevice whose stylus comes in by UDP and whose force goes out.
class UdpHapticDevice final : public HapticDevice {
 public:
  UdpHapticDevice(const std::string& local, const std::string& peer,
                  std::int64_t max_delay_ns = 50'000'000);
  std::optional<StylusSample> latest_sample() override;
  std::optional<StylusSample> wait_for_sample(std::chrono::steady_clock::time_point after,
                                              std::chrono::milliseconds timeout) override;
  void command_force(const Eigen::Vector3d& force_n) override;
  Receiver::Counts counts() const { return endpoint_.counts(); }
  std::uint16_t local_port() const { return endpoint_.local_port(); }

 private:
  Endpoint endpoint_;
};

}  // namespace conav::devices::udp
