#include "clients/relay/link_relay.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <stdexcept>
#include <string>
#include <thread>

#include <gtest/gtest.h>

namespace conav::clients {
namespace {

using Clock = std::chrono::steady_clock;

/// An echo server on a free loopback port, one connection at a time.
class Echo {
 public:
  Echo() {
    fd_ = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    ::inet_pton(AF_INET, "127.0.0.1", &a.sin_addr);
    ::bind(fd_, reinterpret_cast<sockaddr*>(&a), sizeof(a));
    ::listen(fd_, 4);
    socklen_t n = sizeof(a);
    ::getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &n);
    port_ = ntohs(a.sin_port);
    thread_ = std::thread([this] {
      const int c = ::accept(fd_, nullptr, nullptr);
      if (c < 0) return;
      char buf[4096];
      for (ssize_t r; (r = ::read(c, buf, sizeof(buf))) > 0;) {
        if (::write(c, buf, static_cast<std::size_t>(r)) != r) break;
      }
      ::close(c);
    });
  }
  ~Echo() {
    ::shutdown(fd_, SHUT_RDWR);
    ::close(fd_);
    thread_.join();
  }
  std::string address() const { return "127.0.0.1:" + std::to_string(port_); }

 private:
  int fd_ = -1;
  int port_ = 0;
  std::thread thread_;
};

int connect_to(const std::string& address) {
  const auto colon = address.rfind(':');
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<std::uint16_t>(std::stoi(address.substr(colon + 1))));
  ::inet_pton(AF_INET, address.substr(0, colon).c_str(), &a.sin_addr);
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  if (::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof(a)) != 0) {
    throw std::runtime_error("connect " + address);
  }
  const int one = 1;
  ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof(one));
  return fd;
}

/// Sends one byte and waits (up to 5 s) for it to come back; the round trip in seconds.
double echo_round_trip(int fd, char byte) {
  const auto t0 = Clock::now();
  EXPECT_EQ(::write(fd, &byte, 1), 1);
  pollfd p{fd, POLLIN, 0};
  EXPECT_EQ(::poll(&p, 1, 5000), 1);
  char back = 0;
  EXPECT_EQ(::read(fd, &back, 1), 1);
  EXPECT_EQ(back, byte);
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

/// Reads until `n` bytes came (each wait at most 5 s); what came.
std::string read_bytes(int fd, std::size_t n) {
  std::string got;
  while (got.size() < n) {
    pollfd p{fd, POLLIN, 0};
    if (::poll(&p, 1, 5000) != 1) break;
    char buf[4096];
    const ssize_t r = ::read(fd, buf, sizeof(buf));
    if (r <= 0) break;
    got.append(buf, static_cast<std::size_t>(r));
  }
  return got;
}

TEST(LinkRelayTest, EveryByteComesThroughInOrderAtLeastTheDelayLateEachWay) {
  Echo echo;
  Impairment m;
  m.delay_ms = 40;
  m.jitter_ms = 10;
  LinkRelay relay("127.0.0.1:0", echo.address(), m);
  const int fd = connect_to(relay.address());
  for (char c = 'a'; c < 'f'; ++c) {
    EXPECT_GE(echo_round_trip(fd, c), 2 * (0.040 - 0.010)) << "delayed both ways";
  }
  // A burst keeps its order through the jitter.
  std::string sent;
  for (int i = 0; i < 200; ++i) sent += static_cast<char>('A' + i % 26);
  for (char c : sent) ASSERT_EQ(::write(fd, &c, 1), 1);
  EXPECT_EQ(read_bytes(fd, sent.size()), sent);
  ::close(fd);
}

TEST(LinkRelayTest, ACutHoldsTheBytesAndDeliversThemAllWhenTheLinkIsBack) {
  Echo echo;
  Impairment m;
  m.cut_at_s = 0.2;
  m.cut_for_s = 0.5;
  LinkRelay relay("127.0.0.1:0", echo.address(), m);
  const int fd = connect_to(relay.address());
  echo_round_trip(fd, 'x');
  std::this_thread::sleep_until(relay.cut_begin() + std::chrono::milliseconds(50));
  const double t = echo_round_trip(fd, 'y');
  EXPECT_GE(Clock::now(), relay.cut_end()) << "nothing crossed while the link was down";
  EXPECT_GT(t, 0.3);
  // Compared with the held byte's, not with a number of seconds: a busy machine slows both.
  EXPECT_LT(echo_round_trip(fd, 'z'), t) << "and the link is back: no cut to wait for";
  ::close(fd);
}

TEST(LinkRelayTest, ABandwidthCapSlowsABulkTransfer) {
  Echo echo;
  Impairment m;
  m.kbps = 400;  // 50 kB/s: 10 kB takes 0.2 s each way.
  LinkRelay relay("127.0.0.1:0", echo.address(), m);
  const int fd = connect_to(relay.address());
  const std::string block(10000, 'q');
  const auto t0 = Clock::now();
  ASSERT_EQ(::write(fd, block.data(), block.size()), static_cast<ssize_t>(block.size()));
  EXPECT_EQ(read_bytes(fd, block.size()), block);
  EXPECT_GE(std::chrono::duration<double>(Clock::now() - t0).count(), 0.2);
  ::close(fd);
}

TEST(LinkRelayTest, OnlyLoopbackAddresses) {
  EXPECT_THROW(LinkRelay("0.0.0.0:0", "127.0.0.1:1", {}), std::runtime_error);
  EXPECT_THROW(LinkRelay("127.0.0.1:0", "10.1.2.3:80", {}), std::runtime_error);
  EXPECT_THROW(LinkRelay("127.0.0.1", "127.0.0.1:1", {}), std::runtime_error);
  EXPECT_TRUE(is_loopback_host("127.0.0.2"));
  EXPECT_TRUE(is_loopback_host("::1"));
  EXPECT_FALSE(is_loopback_host("192.168.1.1"));
}

}  // namespace
}  // namespace conav::clients
