// The simulated robot's camera (the pilot's eyes, as the seed's pilot had them), read as a
// ROS 2 node would: conav-sim-robot with a world and --camera-topic publishes
// sensor_msgs/CompressedImage over Cyclone DDS, best effort; this test subscribes, decodes
// every JPEG (libjpeg-turbo), reads the capture time painted into its pixels and checks it
// against the image's header stamp, and sees the obstacle ahead in the middle of the frame.
// Then the whole way: conav-robot reads that camera and streams it to its session, and a
// watcher (the watch token) gets the session's latest frames from the server.
#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <thread>
#include <vector>

#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "conav/v1/conav.grpc.pb.h"
#include "devices/dds/ros2_conversions.h"
#include "devices/dds/ros2_entities.h"
#include "devices/sim/jpeg_codec.h"
#include "ros2_messages.h"
#include "tests/integration/process.h"
#include "tests/integration/recording_readers.h"

namespace conav::testing {
namespace {

namespace dds = devices::dds;
const std::string kSimRobot = CONAV_SIM_ROBOT_PATH;
const std::string kServer = CONAV_SERVER_PATH;
const std::string kCtl = CONAV_CTL_PATH;
const std::string kRobot = CONAV_ROBOT_PATH;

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

TEST(SimCameraTest, TheRobotsCameraReachesAWatcherThroughTheServer) {
  ::setenv("CYCLONEDDS_URI", "file://" CONAV_SOURCE_DIR "/deploy/cyclonedds.xml", 1);
  const std::string world = temp_path("camera_world2.yaml");
  std::ofstream(world) << "name: camera-room\nbounds: [0, 0, 10, 6]\nobstacles:\n"
                          "  - {x: 4.0, y: 3.0, r: 0.3}\nstart: [1, 3, 0]\n";
  const std::string recordings = temp_path("camera_recordings");
  std::filesystem::create_directories(recordings);
  const std::string config = temp_path("camera_server.yaml");
  std::ofstream(config) << "recording:\n  dir: " << recordings << "\n  camera_fps: 5\n";
  ChildProcess server({kServer, "--config", config, "--listen", "127.0.0.1:0", "--metrics-listen",
                       "off", "--store", test_store()});
  const std::string address = start_server(server);
  const ProcessResult made =
      run_process(kCtl + " --server " + address + " --json create-session --record --start 1,2,0");
  ASSERT_EQ(made.exit_code, 0) << made.err;
  const nlohmann::json j = nlohmann::json::parse(made.out);
  const std::string id = j["session_id"], token = j["token"], watch_token = j["watch_token"];
  const std::string topic = "/conav_camera_test2/image_raw/compressed";
  ChildProcess sim({kSimRobot, "--world", world, "--odom-topic", "/conav_camera_test2/odom",
                    "--cmd-vel-topic", "/conav_camera_test2/cmd_vel", "--scan-topic",
                    "/conav_camera_test2/scan", "--camera-topic", topic, "--camera-hz", "15"});
  ChildProcess robot({kRobot, "--server", address, "--session", id, "--token", token, "--base",
                      "dds", "--odom-topic", "/conav_camera_test2/odom", "--cmd-vel-topic",
                      "/conav_camera_test2/cmd_vel", "--scan-topic", "", "--camera-topic", topic});

  const auto channel = grpc::CreateChannel(address, grpc::InsecureChannelCredentials());
  auto stub = v1::CoNav::NewStub(channel);
  grpc::ClientContext ctx;
  ctx.AddMetadata("x-conav-session", id);
  ctx.AddMetadata("x-conav-token", watch_token);
  ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(30));
  auto reader = stub->WatchCamera(&ctx, v1::WatchCameraRequest());
  std::vector<v1::CameraFrame> frames;
  for (v1::CameraFrame f; frames.size() < 20 && reader->Read(&f);) frames.push_back(f);
  ctx.TryCancel();
  (void)reader->Finish();
  robot.signal(SIGTERM);
  std::vector<std::string> said;
  for (std::string l; !(l = robot.read_line(3000)).empty();) said.push_back(l);
  EXPECT_EQ(robot.wait(5000), 0);
  sim.signal(SIGTERM);
  EXPECT_EQ(sim.wait(5000), 0);
  ASSERT_EQ(
      run_process(kCtl + " --server " + address + " close " + id + " --token " + token).exit_code,
      0);
  const nlohmann::json replayed = replay_when_complete(kCtl, recordings + "/" + id + ".mcap");
  server.signal(SIGTERM);
  EXPECT_EQ(server.wait(5000), 0);

  ASSERT_EQ(frames.size(), 20u) << "frames came through the server";
  // Recorded at recording.camera_fps (5), not at the camera's 15: a third of the frames.
  const double watched_s = frames.back().image_stamp_s() - frames.front().image_stamp_s();
  const int recorded = replayed["messages"].value("/robot/camera", 0);
  std::printf("camera recorded: %d frames (5 a second of a drive of at least %.2f s)\n", recorded,
              watched_s);
  EXPECT_GE(recorded, 3);
  EXPECT_LT(recorded, 20) << "fewer than were sent";
  std::vector<double> latency_ms;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const v1::CameraFrame& f = frames[i];
    if (i > 0) {
      EXPECT_GT(f.seq(), frames[i - 1].seq()) << "each newer than the last";
    }
    EXPECT_EQ(f.format(), "jpeg");
    const sensing::RgbImage img = devices::decode_jpeg(f.data());
    const auto painted = sensing::read_time_strip(img);
    ASSERT_TRUE(painted.has_value());
    EXPECT_NEAR(static_cast<double>(*painted) * 1e-6, f.image_stamp_s(), 2e-6)
        << "the frame is the camera's, its stamp its own";
    EXPECT_LE(f.image_stamp_s(), f.sent_s());
    EXPECT_LE(f.sent_s(), f.received_s() + 0.001) << "one machine, one clock";
    latency_ms.push_back((f.received_s() - f.image_stamp_s()) * 1e3);
  }
  std::sort(latency_ms.begin(), latency_ms.end());
  std::printf("camera through the server: capture -> server p50 %.1f ms, max %.1f ms\n",
              latency_ms[latency_ms.size() / 2], latency_ms.back());
  bool counted = false;
  for (const std::string& l : said) counted = counted || l.find("camera: ") != std::string::npos;
  EXPECT_TRUE(counted) << "conav-robot accounts for its frames";
}

}  // namespace
}  // namespace conav::testing
