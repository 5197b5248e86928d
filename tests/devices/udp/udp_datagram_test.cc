#include "devices/udp/udp_datagram.h"

#include <gtest/gtest.h>

namespace conav::devices::udp {
namespace {

Datagram stylus(std::uint64_t seq, std::int64_t stamp_ns) {
  return Datagram{Kind::kStylus, seq, stamp_ns, Eigen::Vector3d(0.01, -0.02, 0.03), true};
}

TEST(UdpDatagramTest, RoundTrips) {
  const Datagram d = stylus(42, 123456789);
  const Bytes b = encode(d);
  const Decoded back = decode(b);
  ASSERT_TRUE(back.datagram);
  EXPECT_EQ(back.datagram->seq, 42u);
  EXPECT_EQ(back.datagram->stamp_ns, 123456789);
  EXPECT_EQ(back.datagram->payload, d.payload);
  EXPECT_TRUE(back.datagram->button);
  EXPECT_EQ(back.datagram->kind, Kind::kStylus);
}

TEST(UdpDatagramTest, RefusesEveryMalformation) {
  const Bytes good = encode(stylus(1, 1));
  const auto reason = [](std::span<const std::uint8_t> b) {
    const Decoded d = decode(b);
    EXPECT_FALSE(d.datagram);
    return d.reason;
  };
  EXPECT_EQ(reason(std::span(good.data(), 40)), Malformed::kSize);
  Bytes b = good;
  b[0] ^= 0xFF;
  EXPECT_EQ(reason(b), Malformed::kMagic);
  b = good;
  b[4] = 9;
  EXPECT_EQ(reason(b), Malformed::kVersion);
  b = good;
  b[5] = 7;
  EXPECT_EQ(reason(b), Malformed::kKind);
  b = good;
  b[30] ^= 0x01;  // A flipped payload bit.
  EXPECT_EQ(reason(b), Malformed::kChecksum);
  Datagram nan = stylus(1, 1);
  nan.payload.x() = NAN;
  EXPECT_EQ(reason(encode(nan)), Malformed::kNonFinite);
  Datagram far = stylus(1, 1);
  far.payload.y() = 3.0;  // 3 m from the stylus's centre.
  EXPECT_EQ(reason(encode(far)), Malformed::kOutOfRange);
  Datagram force{Kind::kForce, 1, 1, Eigen::Vector3d(0, 0, 250.0), false};
  EXPECT_EQ(reason(encode(force)), Malformed::kOutOfRange);
}

TEST(UdpReceiverTest, RefusesAndCountsReorderedStaleAndMalformedSurvivesLoss) {
  Receiver r(50'000'000);                     // 50 ms.
  const std::int64_t offset = 1'000'000'000;  // The clocks need not agree.
  EXPECT_TRUE(r.accept(encode(stylus(1, 0)), Kind::kStylus, offset));
  EXPECT_TRUE(r.accept(encode(stylus(5, 4'000'000)), Kind::kStylus, offset + 4'000'000))
      << "2 to 4 lost: fine";
  EXPECT_FALSE(r.accept(encode(stylus(3, 2'000'000)), Kind::kStylus, offset + 5'000'000))
      << "older than the last accepted";
  EXPECT_FALSE(r.accept(encode(stylus(5, 4'000'000)), Kind::kStylus, offset + 6'000'000))
      << "a duplicate";
  // Sent at 6 ms, arriving 100 ms later than the fastest path: stale.
  EXPECT_FALSE(r.accept(encode(stylus(6, 6'000'000)), Kind::kStylus, offset + 106'000'000));
  EXPECT_TRUE(r.accept(encode(stylus(7, 110'000'000)), Kind::kStylus, offset + 111'000'000));
  const std::uint8_t junk[10] = {1, 2, 3};
  EXPECT_FALSE(r.accept(junk, Kind::kStylus, offset + 112'000'000));
  Datagram force{Kind::kForce, 8, 112'000'000, Eigen::Vector3d::Zero(), false};
  EXPECT_FALSE(r.accept(encode(force), Kind::kStylus, offset + 113'000'000)) << "wrong kind";
  EXPECT_EQ(r.counts().accepted, 3u);
  EXPECT_EQ(r.counts().reordered, 2u);
  EXPECT_EQ(r.counts().stale, 1u);
  EXPECT_EQ(r.counts().malformed, 2u);
}

}  // namespace
}  // namespace conav::devices::udp
