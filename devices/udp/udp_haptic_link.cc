#include <utility>  // Before Asio: Boost 1.74 under C++20 needs it.

#include "devices/udp/udp_haptic_link.h"

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <stdexcept>
#include <thread>

#include <boost/asio.hpp>

namespace conav::devices::udp {

namespace asio = boost::asio;
using asio::ip::udp;

namespace {

std::int64_t now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

udp::endpoint resolve(asio::io_context& io, const std::string& address) {
  const auto colon = address.rfind(':');
  if (colon == std::string::npos) throw std::runtime_error("'" + address + "' is not host:port");
  udp::resolver r(io);
  boost::system::error_code ec;
  const auto results =
      r.resolve(udp::v4(), address.substr(0, colon), address.substr(colon + 1), ec);
  if (ec || results.empty())
    throw std::runtime_error("cannot resolve " + address + ": " + ec.message());
  return *results.begin();
}

}  // namespace

struct Endpoint::Impl {
  asio::io_context io;
  udp::socket socket{io};
  std::optional<udp::endpoint> peer;  ///< Guarded by mutex once the thread runs.
  bool fixed_peer = false;
  Kind receives;
  mutable std::mutex mutex;
  mutable std::condition_variable arrived;  ///< Notified on each accepted datagram.
  Receiver receiver;
  std::optional<std::pair<Datagram, std::chrono::steady_clock::time_point>> latest;
  std::array<std::uint8_t, 512> buffer{};
  udp::endpoint sender;
  std::uint64_t seq = 0;
  std::thread thread;

  Impl(Kind k, std::int64_t max_delay_ns) : receives(k), receiver(max_delay_ns) {}

  void receive() {
    socket.async_receive_from(asio::buffer(buffer), sender, [this](auto ec, std::size_t n) {
      if (ec == asio::error::operation_aborted) return;
      if (!ec) {
        bool accepted = false;
        {
          const std::lock_guard lock(mutex);
          const auto d = receiver.accept(std::span(buffer.data(), n), receives, now_ns());
          if (d) {
            latest = {{*d, std::chrono::steady_clock::now()}};
            if (!fixed_peer) peer = sender;
            accepted = true;
          }
        }
        if (accepted) arrived.notify_all();
      }
      receive();
    });
  }
};

Endpoint::Endpoint(const std::string& local, const std::string& peer, Kind receives,
                   std::int64_t max_delay_ns)
    : impl_(std::make_unique<Impl>(receives, max_delay_ns)) {
  const udp::endpoint bind_to = resolve(impl_->io, local);
  boost::system::error_code ec;
  impl_->socket.open(udp::v4(), ec);
  if (!ec) impl_->socket.bind(bind_to, ec);
  if (ec) throw std::runtime_error("cannot bind UDP " + local + ": " + ec.message());
  if (!peer.empty()) {
    impl_->peer = resolve(impl_->io, peer);
    impl_->fixed_peer = true;
  }
  impl_->receive();
  impl_->thread = std::thread([this] { impl_->io.run(); });
}

Endpoint::~Endpoint() {
  impl_->io.stop();
  impl_->thread.join();
}

std::uint16_t Endpoint::local_port() const { return impl_->socket.local_endpoint().port(); }

void Endpoint::send(Kind kind, const Eigen::Vector3d& payload, bool button) {
  std::optional<udp::endpoint> to;
  Datagram d;
  {
    const std::lock_guard lock(impl_->mutex);
    to = impl_->peer;
    d.seq = ++impl_->seq;
  }
  if (!to) return;  // Nobody to talk to yet: the device's first datagram names it.
  d.kind = kind;
  d.stamp_ns = now_ns();
  d.payload = payload;
  d.button = button;
  const Bytes bytes = encode(d);
  boost::system::error_code ec;
  impl_->socket.send_to(asio::buffer(bytes), *to, 0, ec);  // Loss is survivable: no retry.
}

std::optional<std::pair<Datagram, std::chrono::steady_clock::time_point>> Endpoint::latest() const {
  const std::lock_guard lock(impl_->mutex);
  return impl_->latest;
}

std::optional<std::pair<Datagram, std::chrono::steady_clock::time_point>> Endpoint::wait_newer(
    std::chrono::steady_clock::time_point after, std::chrono::milliseconds timeout) const {
  std::unique_lock lock(impl_->mutex);
  const bool fresh = impl_->arrived.wait_for(
      lock, timeout, [&] { return impl_->latest && impl_->latest->second > after; });
  return fresh ? impl_->latest : std::nullopt;
}

Receiver::Counts Endpoint::counts() const {
  const std::lock_guard lock(impl_->mutex);
  return impl_->receiver.counts();
}

UdpHapticDevice::UdpHapticDevice(const std::string& local, const std::string& peer,
                                 std::int64_t max_delay_ns)
    : endpoint_(local, peer, Kind::kStylus, max_delay_ns) {}

std::optional<StylusSample> UdpHapticDevice::latest_sample() {
  const auto l = endpoint_.latest();
  if (!l) return std::nullopt;
  return StylusSample{l->first.payload, l->first.button, l->second};
}

std::optional<StylusSample> UdpHapticDevice::wait_for_sample(
    std::chrono::steady_clock::time_point after, std::chrono::milliseconds timeout) {
  const auto l = endpoint_.wait_newer(after, timeout);
  if (!l) return std::nullopt;
  return StylusSample{l->first.payload, l->first.button, l->second};
}

void UdpHapticDevice::command_force(const Eigen::Vector3d& force_n) {
  endpoint_.send(Kind::kForce, force_n.allFinite() ? force_n : Eigen::Vector3d::Zero(), false);
}

}  // namespace conav::devices::udp
