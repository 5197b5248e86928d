// Real UDP sockets on loopback.
#include "devices/udp/udp_haptic_link.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <thread>

#include <gtest/gtest.h>

#include "tests/support/eventually.h"

namespace conav::devices::udp {
namespace {

using namespace std::chrono_literals;

using conav::testing::eventually;

TEST(UdpLinkTest, StylusInForceOutAndGarbageCounted) {
  UdpHapticDevice station("127.0.0.1:0", "");
  const std::string station_addr = "127.0.0.1:" + std::to_string(station.local_port());
  Endpoint device("127.0.0.1:0", station_addr, Kind::kForce, 50'000'000);
  // No stylus yet: nothing to act on, and nowhere to send forces.
  EXPECT_FALSE(station.latest_sample());
  device.send(Kind::kStylus, {0.02, 0.01, 0.0}, true);
  ASSERT_TRUE(eventually([&] { return station.latest_sample().has_value(); }));
  EXPECT_EQ(station.latest_sample()->position_m, Eigen::Vector3d(0.02, 0.01, 0.0));
  EXPECT_TRUE(station.latest_sample()->button);
  // The force goes back to where the stylus came from.
  station.command_force({1.5, -0.5, 0.0});
  ASSERT_TRUE(eventually([&] { return device.latest().has_value(); }));
  EXPECT_EQ(device.latest()->first.payload, Eigen::Vector3d(1.5, -0.5, 0.0));
  // Garbage and NaN from a raw socket are refused and counted, and never acted on.
  const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_port = htons(station.local_port());
  ::inet_pton(AF_INET, "127.0.0.1", &to.sin_addr);
  const char junk[] = "not a datagram";
  ::sendto(fd, junk, sizeof(junk), 0, reinterpret_cast<sockaddr*>(&to), sizeof(to));
  Datagram nan{Kind::kStylus, 99, 0, Eigen::Vector3d(NAN, 0, 0), false};
  const Bytes b = encode(nan);
  ::sendto(fd, b.data(), b.size(), 0, reinterpret_cast<sockaddr*>(&to), sizeof(to));
  ::close(fd);
  ASSERT_TRUE(eventually([&] { return station.counts().malformed == 2; }));
  EXPECT_EQ(station.latest_sample()->position_m, Eigen::Vector3d(0.02, 0.01, 0.0));
  EXPECT_EQ(station.counts().accepted, 1u);
}

TEST(UdpLinkTest, BadAddressesAreReported) {
  EXPECT_THROW(UdpHapticDevice("no-port", ""), std::runtime_error);
  EXPECT_THROW(UdpHapticDevice("256.1.1.1:5000", ""), std::runtime_error);
}

}  // namespace
}  // namespace conav::devices::udp
