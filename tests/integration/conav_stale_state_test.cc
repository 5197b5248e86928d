// The robot stops when what it acts on goes stale: conav-robot on real Cyclone DDS topics,
// fed odometry by this test as a ROS 2 driver would, and a real server and station.
#include <signal.h>

#include <chrono>
#include <cmath>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "devices/dds/ros2_conversions.h"
#include "devices/dds/ros2_entities.h"
#include "ros2_messages.h"
#include "tests/integration/process.h"

namespace conav::testing {
namespace {

using nlohmann::json;
using Clock = std::chrono::steady_clock;
namespace dds = devices::dds;

const std::string kServer = CONAV_SERVER_PATH;
const std::string kCtl = CONAV_CTL_PATH;
const std::string kRobot = CONAV_ROBOT_PATH;
const std::string kStation = CONAV_STATION_PATH;

/// The base's side of the ROS 2 wire: publishes Odometry, reads the Twists; and, when told,
/// TF as odometry and localization publish it (odom -> base, map -> odom on /tf).
class FakeDriver {
 public:
  FakeDriver() {
    participant_ =
        dds::checked(dds_create_participant(DDS_DOMAIN_DEFAULT, nullptr, nullptr), "participant");
    odom_ = dds::make_ros_writer(
        participant_,
        dds::make_ros_topic(participant_, &nav_msgs_msg_dds__Odometry__desc, "/conav_stale/odom"));
    cmd_ =
        dds::make_ros_reader(participant_,
                             dds::make_ros_topic(participant_, &geometry_msgs_msg_dds__Twist__desc,
                                                 "/conav_stale/cmd_vel"),
                             true);
  }
  ~FakeDriver() { dds_delete(participant_); }

  /// Frames of the TF sent with each odometry (empty: none); `map_odom` whether localization
  /// is sending too.
  std::string map_frame, odom_frame, base_frame;
  bool map_odom = true;

  void publish_tf(const std::string& parent, const std::string& child, double x, double y) {
    if (tf_ == 0) {
      tf_ = dds::make_ros_writer(
          participant_,
          dds::make_ros_topic(participant_, &tf2_msgs_msg_dds__TFMessage__desc, "/tf"));
    }
    dds::write_transform(tf_, parent, child, x, y, 0.0);
  }

  void publish(double x, bool valid) {
    if (!base_frame.empty()) {
      publish_tf(odom_frame, base_frame, x, 0.0);
      if (map_odom) publish_tf(map_frame, odom_frame, 1.0, 5.0);
    }
    nav_msgs_msg_dds__Odometry_ m{};
    m.header.stamp = dds::ros_now();
    m.header.frame_id = const_cast<char*>("odom");
    m.child_frame_id = const_cast<char*>("base_link");
    m.pose.pose.position.x = valid ? x : NAN;
    m.pose.pose.orientation = dds::quaternion_of(0.0);
    dds_write(odom_, &m);
  }
  struct Twist {
    dds_time_t sent_ns = 0;  ///< Its source timestamp: when conav-robot wrote it.
    double speed_mps = 0.0;
  };
  /// Every twist received since the last call, oldest first.
  std::vector<Twist> take_all() {
    std::vector<Twist> out;
    void* samples[16] = {nullptr};
    dds_sample_info_t info[16];
    for (dds_return_t n; (n = dds_take(cmd_, samples, info, 16, 16)) > 0;) {
      for (dds_return_t i = 0; i < n; ++i) {
        if (!info[i].valid_data) continue;
        out.push_back({info[i].source_timestamp,
                       static_cast<geometry_msgs_msg_dds__Twist_*>(samples[i])->linear.x});
      }
      dds_return_loan(cmd_, samples, n);
    }
    return out;
  }
  /// Publishes (valid or NaN) odometry at 50 Hz until a twist for which `until` holds, or
  /// `limit` passes; returns how long after the start (s) that twist was written, judged by
  /// its own timestamp (not by when this loop looked), or nothing.
  template <class Until>
  std::optional<double> drive_until(bool publish_at_all, bool valid, Until until,
                                    std::chrono::milliseconds limit) {
    const auto t0 = Clock::now();
    const dds_time_t t0_ns = dds_time();
    double x = 0.0;
    while (Clock::now() - t0 < limit) {
      if (publish_at_all) publish(x += 0.002, valid);
      for (const Twist& t : take_all()) {
        if (until(t.speed_mps)) return 1e-9 * static_cast<double>(t.sent_ns - t0_ns);
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return std::nullopt;
  }
  /// Publishes as drive_until does for `span`; every twist written meanwhile.
  std::vector<Twist> twists_during(bool publish_at_all, bool valid,
                                   std::chrono::milliseconds span) {
    std::vector<Twist> all;
    const auto t0 = Clock::now();
    double x = 0.0;
    while (Clock::now() - t0 < span) {
      if (publish_at_all) publish(x += 0.002, valid);
      for (const Twist& t : take_all()) all.push_back(t);
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return all;
  }

 private:
  dds_entity_t participant_ = 0, odom_ = 0, cmd_ = 0, tf_ = 0;
};

/// A real server with one session, for conav-robot and a station to drive.
class StaleStateTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ::setenv("CYCLONEDDS_URI", "file://" CONAV_SOURCE_DIR "/deploy/cyclonedds.xml", 1);
    server_ = std::make_unique<ChildProcess>(std::vector<std::string>{
        kServer, "--listen", "127.0.0.1:0", "--metrics-listen", "off", "--store", test_store()});
    address = start_server(*server_);
    const ProcessResult made =
        run_process(kCtl + " --server " + address + " --json create-session");
    ASSERT_EQ(made.exit_code, 0) << made.err;
    const json j = json::parse(made.out);
    id = j["session_id"];
    token = j["token"];
  }
  void TearDown() override {
    server_->signal(SIGTERM);
    EXPECT_EQ(server_->wait(5000), 0);
  }
  /// conav-robot on the fake driver's topics, with `extra` flags.
  std::vector<std::string> robot_args(const std::vector<std::string>& extra = {}) const {
    std::vector<std::string> a{kRobot,
                               "--server",
                               address,
                               "--session",
                               id,
                               "--token",
                               token,
                               "--base",
                               "dds",
                               "--odom-topic",
                               "/conav_stale/odom",
                               "--cmd-vel-topic",
                               "/conav_stale/cmd_vel"};
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
  }

  std::unique_ptr<ChildProcess> server_;
  std::string address, id, token;
};

TEST_F(StaleStateTest, NoOrOnlyNaNOdometryStopsTheRobotWithin300Ms) {
  FakeDriver driver;
  ChildProcess robot(robot_args());
  ChildProcess station({kStation, "--server", address, "--session", id, "--token", token});
  const auto moving = [](double v) { return std::abs(v) > 1e-6; };
  const auto stopped = [](double v) { return v == 0.0; };
  using std::chrono::milliseconds;
  ASSERT_TRUE(driver.drive_until(true, true, moving, milliseconds(15000)))
      << "with fresh odometry the station's commands drive the base";

  // Breaking it looks like: a twist that moves after the first zero while nothing fresh came
  // (the deadman's zero, then the server's next command driving on a stale pose), or the
  // first zero later than the 200 ms odometry timeout and a 20 ms cmd_vel period allow.
  const auto stays_stopped = [&](bool publish_at_all, bool valid, const char* what) {
    int moving_twists = 0;
    const auto during = driver.twists_during(publish_at_all, valid, milliseconds(1000));
    for (const auto& t : during) moving_twists += moving(t.speed_mps) ? 1 : 0;
    EXPECT_GT(during.size(), 20u) << what << ": the base is still told a twist at 50 Hz";
    EXPECT_EQ(moving_twists, 0) << what << ": the base stays at zero until fresh odometry";
  };
  // Odometry stops altogether.
  const auto silent = driver.drive_until(false, true, stopped, milliseconds(2000));
  ASSERT_TRUE(silent) << "still driving on stale odometry";
  EXPECT_LE(*silent, 0.3);
  stays_stopped(false, true, "no odometry");

  ASSERT_TRUE(driver.drive_until(true, true, moving, milliseconds(5000))) << "and it resumes";
  // Only NaN odometry: every sample refused, so nothing fresh.
  const auto nan = driver.drive_until(true, false, stopped, milliseconds(2000));
  ASSERT_TRUE(nan) << "still driving on refused odometry";
  EXPECT_LE(*nan, 0.3);
  stays_stopped(true, false, "NaN odometry");
  ASSERT_TRUE(driver.drive_until(true, true, moving, milliseconds(5000)))
      << "and it resumes once fresh odometry returns";
  std::printf("zero twist after the odometry stopped: %.0f ms; after NaN only: %.0f ms\n",
              1e3 * *silent, 1e3 * *nan);

  robot.signal(SIGTERM);
  EXPECT_EQ(robot.wait(5000), 0);
  std::string line, last_refused;
  while (!(line = robot.read_line(500)).empty()) {
    if (line.find("odometry samples refused") != std::string::npos) last_refused = line;
  }
  EXPECT_NE(last_refused.find("refused (non-finite or degenerate) "), std::string::npos)
      << "the refusals are reported";
  EXPECT_EQ(last_refused.find("degenerate) 0"), std::string::npos) << last_refused;
  station.signal(SIGTERM);
  station.wait(5000);
}

// With the pose from TF (--pose-source tf): localization that stops sending map -> odom while
// the odometry goes on makes the pose stale (--map-tf-timeout-ms), and the robot stops.
// Breaking it looks like: the robot driving on odometry alone once localization is gone (the
// CBF guarding a place the robot is drifting away from).
TEST_F(StaleStateTest, WithThePoseFromTfLostLocalizationStopsTheRobotWithinItsTimeout) {
  FakeDriver driver;
  driver.map_frame = "stale_map";
  driver.odom_frame = "stale_odom";
  driver.base_frame = "stale_base";
  ChildProcess robot(
      robot_args({"--pose-source", "tf", "--map-frame", "stale_map", "--odom-frame", "stale_odom",
                  "--base-frame", "stale_base", "--map-tf-timeout-ms", "500"}));
  ChildProcess station({kStation, "--server", address, "--session", id, "--token", token});
  const auto moving = [](double v) { return std::abs(v) > 1e-6; };
  const auto stopped = [](double v) { return v == 0.0; };
  using std::chrono::milliseconds;
  ASSERT_TRUE(driver.drive_until(true, true, moving, milliseconds(15000)))
      << "localized, the station's commands drive the base";
  driver.map_odom = false;  // Localization stops; odometry and odom -> base go on.
  const auto lost = driver.drive_until(true, true, stopped, milliseconds(3000));
  ASSERT_TRUE(lost) << "still driving without localization";
  EXPECT_LE(*lost, 0.5 + 0.3) << "the map timeout, then the hold's 200 ms and a cmd_vel period";
  int moving_twists = 0;
  for (const auto& t : driver.twists_during(true, true, milliseconds(1000))) {
    moving_twists += moving(t.speed_mps) ? 1 : 0;
  }
  EXPECT_EQ(moving_twists, 0) << "it stays stopped while localization is gone";
  driver.map_odom = true;
  ASSERT_TRUE(driver.drive_until(true, true, moving, milliseconds(5000)))
      << "and drives again once localization is back";
  std::printf("zero twist after map -> odom stopped: %.0f ms\n", 1e3 * *lost);
  robot.signal(SIGTERM);
  EXPECT_EQ(robot.wait(5000), 0);
  station.signal(SIGTERM);
  station.wait(5000);
}

}  // namespace
}  // namespace conav::testing
