// The simulated robot's camera (the pilot's eyes, as the seed's pilot had them), read as a
// ROS 2 node would: conav-sim-robot with a world and --camera-topic publishes
// sensor_msgs/CompressedImage over Cyclone DDS, best effort; this test subscribes, decodes
// every JPEG (libjpeg-turbo), reads the capture time painted into its pixels and checks it
// against the image's header stamp, and sees the obstacle ahead in the middle of the frame.
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <fstream>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "devices/dds/ros2_conversions.h"
#include "devices/dds/ros2_entities.h"
#include "devices/sim/jpeg_codec.h"
#include "ros2_messages.h"
#include "tests/integration/process.h"

namespace conav::testing {
namespace {

namespace dds = devices::dds;
const std::string kSimRobot = CONAV_SIM_ROBOT_PATH;

struct Frame {
  std::uint64_t header_us = 0;
  std::string format, frame_id, jpeg;
};

TEST(SimCameraTest, TheSimulatedRobotsCameraShowsItsWorldWithTheCaptureTimeInItsPixels) {
  ::setenv("CYCLONEDDS_URI", "file://" CONAV_SOURCE_DIR "/deploy/cyclonedds.xml", 1);
  const std::string world = temp_path("camera_world.yaml");
  // A person-sized obstacle 3 m straight ahead of the robot's start.
  std::ofstream(world) << "name: camera-room\nbounds: [0, 0, 10, 6]\nobstacles:\n"
                          "  - {x: 4.0, y: 3.0, r: 0.3}\nstart: [1, 3, 0]\n";
  const dds_entity_t p =
      dds::checked(dds_create_participant(DDS_DOMAIN_DEFAULT, nullptr, nullptr), "participant");
  const dds_entity_t reader =
      dds::make_ros_reader(p,
                           dds::make_ros_topic(p, &sensor_msgs_msg_dds__CompressedImage__desc,
                                               "/conav_camera_test/image_raw/compressed"),
                           false);
  ChildProcess sim({kSimRobot, "--world", world, "--odom-topic", "/conav_camera_test/odom",
                    "--cmd-vel-topic", "/conav_camera_test/cmd_vel", "--scan-topic",
                    "/conav_camera_test/scan", "--camera-topic",
                    "/conav_camera_test/image_raw/compressed", "--camera-hz", "15"});
  std::vector<Frame> frames;
  // Bounded: 20 frames or 20 s, whichever comes first (a busy machine only slows it).
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (frames.size() < 20 && std::chrono::steady_clock::now() < until) {
    dds::take_each<sensor_msgs_msg_dds__CompressedImage_>(reader, [&](const auto& m) {
      Frame f;
      f.header_us = static_cast<std::uint64_t>(m.header.stamp.sec) * 1'000'000 +
                    m.header.stamp.nanosec / 1000;
      f.format = m.format;
      f.frame_id = m.header.frame_id;
      f.jpeg.assign(reinterpret_cast<const char*>(m.data._buffer), m.data._length);
      frames.push_back(std::move(f));
    });
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  sim.signal(SIGTERM);
  std::vector<std::string> said;
  for (std::string l; !(l = sim.read_line(3000)).empty();) said.push_back(l);
  EXPECT_EQ(sim.wait(5000), 0);
  dds_delete(p);

  ASSERT_GE(frames.size(), 20u) << "frames came";
  std::uint64_t last_us = 0;
  for (const Frame& f : frames) {
    EXPECT_EQ(f.format, "jpeg");
    EXPECT_EQ(f.frame_id, "camera");
    const sensing::RgbImage img = devices::decode_jpeg(f.jpeg);
    ASSERT_EQ(img.width, 320);
    ASSERT_EQ(img.height, 240);
    // The pixels say when the frame was taken: the header's stamp, to the microsecond.
    EXPECT_EQ(sensing::read_time_strip(img), f.header_us);
    EXPECT_GT(f.header_us, last_us) << "each frame later than the last";
    last_us = f.header_us;
    const std::uint8_t* px = img.at(160, 120);
    EXPECT_GT(px[0], 2 * px[1]) << "the obstacle ahead, red, in the middle";
  }
  const double span_s =
      static_cast<double>(frames.back().header_us - frames.front().header_us) * 1e-6;
  std::printf("camera: %zu frames over %.2f s (%.1f a second), %zu bytes each\n", frames.size(),
              span_s, static_cast<double>(frames.size() - 1) / span_s, frames.back().jpeg.size());
  bool counted = false;
  for (const std::string& l : said)
    counted = counted || l.find("camera frames") != std::string::npos;
  EXPECT_TRUE(counted) << "conav-sim-robot counts its frames";
}

}  // namespace
}  // namespace conav::testing
