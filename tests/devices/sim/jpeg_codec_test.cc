#include "devices/sim/jpeg_codec.h"

#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

namespace conav::devices {
namespace {

TEST(JpegCodecTest, ASimulatedFrameSurvivesJpegWithItsCaptureTimeReadable) {
  const std::vector<geometry::Circle> person{{Eigen::Vector2d(4, 3), 0.3}};
  sensing::RgbImage frame = sensing::render_camera(person, {0, 0, 10, 6}, {1, 3, 0}, {});
  const std::uint64_t stamp_us = 1'766'000'000'123'456;
  sensing::paint_time_strip(frame, stamp_us);
  for (const int quality : {50, 85}) {
    const std::string jpeg = encode_jpeg(frame, quality);
    ASSERT_GT(jpeg.size(), 1000u);
    EXPECT_LT(jpeg.size(), 320u * 240u * 3u / 5u) << "compressed";
    EXPECT_EQ(static_cast<unsigned char>(jpeg[0]), 0xffu);  // SOI
    EXPECT_EQ(static_cast<unsigned char>(jpeg[1]), 0xd8u);
    const sensing::RgbImage back = decode_jpeg(jpeg);
    ASSERT_EQ(back.width, 320);
    ASSERT_EQ(back.height, 240);
    EXPECT_EQ(sensing::read_time_strip(back), stamp_us) << "quality " << quality;
    // The obstacle's red is still where it was.
    const std::uint8_t* px = back.at(160, 120);
    EXPECT_GT(px[0], 2 * px[1]) << "quality " << quality;
  }
  EXPECT_THROW(decode_jpeg("not a jpeg"), std::runtime_error);
}

}  // namespace
}  // namespace conav::devices
