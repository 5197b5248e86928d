// The robot stops when what it acts on goes stale: conav-robot on real Cyclone DDS topics,
// fed odometry by this test as a ROS 2 driver would, and a real server and station.
#include <signal.h>

#include <chrono>
#include <cmath>
#include <thread>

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

/// The base's side of the ROS 2 wire: publishes Odometry, reads the Twists.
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

  void publish(double x, bool valid) {
    nav_msgs_msg_dds__Odometry_ m{};
    m.header.stamp = dds::ros_now();
    m.header.frame_id = const_cast<char*>("odom");
    m.child_frame_id = const_cast<char*>("base_link");
    m.pose.pose.position.x = valid ? x : NAN;
    m.pose.pose.orientation = dds::quaternion_of(0.0);
    dds_write(odom_, &m);
  }
  /// The latest twist received, if any came.
  std::optional<double> take_speed() {
    std::optional<double> v;
    void* samples[16] = {nullptr};
    dds_sample_info_t info[16];
    const dds_return_t n = dds_take(cmd_, samples, info, 16, 16);
    for (dds_return_t i = 0; i < n; ++i) {
      if (info[i].valid_data) v = static_cast<geometry_msgs_msg_dds__Twist_*>(samples[i])->linear.x;
    }
    if (n > 0) dds_return_loan(cmd_, samples, n);
    return v;
  }
  /// Publishes (valid or NaN) odometry at 50 Hz until `until` holds for the speed commanded,
  /// or `limit` passes; returns the time it took, or nothing.
  template <class Until>
  std::optional<double> drive_until(bool publish_at_all, bool valid, Until until,
                                    std::chrono::milliseconds limit) {
    const auto t0 = Clock::now();
    double x = 0.0;
    while (Clock::now() - t0 < limit) {
      if (publish_at_all) publish(x += 0.002, valid);
      if (const auto v = take_speed(); v && until(*v)) {
        return std::chrono::duration<double>(Clock::now() - t0).count();
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return std::nullopt;
  }

 private:
  dds_entity_t participant_ = 0, odom_ = 0, cmd_ = 0;
};

TEST(StaleStateTest, NoOrOnlyNaNOdometryStopsTheRobotWithin300Ms) {
  ::setenv("CYCLONEDDS_URI", "file://" CONAV_SOURCE_DIR "/deploy/cyclonedds.xml", 1);
  ChildProcess server(
      {kServer, "--listen", "127.0.0.1:0", "--metrics-listen", "off", "--store", test_store()});
  const std::string address = start_server(server);
  const ProcessResult made = run_process(kCtl + " --server " + address + " --json create-session");
  ASSERT_EQ(made.exit_code, 0) << made.err;
  const json j = json::parse(made.out);
  const std::string id = j["session_id"], token = j["token"];
  FakeDriver driver;
  ChildProcess robot({kRobot, "--server", address, "--session", id, "--token", token, "--base",
                      "dds", "--odom-topic", "/conav_stale/odom", "--cmd-vel-topic",
                      "/conav_stale/cmd_vel"});
  ChildProcess station({kStation, "--server", address, "--session", id, "--token", token});
  const auto moving = [](double v) { return std::abs(v) > 1e-6; };
  const auto stopped = [](double v) { return v == 0.0; };
  using std::chrono::milliseconds;
  ASSERT_TRUE(driver.drive_until(true, true, moving, milliseconds(15000)))
      << "with fresh odometry the station's commands drive the base";

  // Odometry stops altogether.
  const auto silent = driver.drive_until(false, true, stopped, milliseconds(2000));
  ASSERT_TRUE(silent) << "still driving on stale odometry";
  EXPECT_LE(*silent, 0.3);

  ASSERT_TRUE(driver.drive_until(true, true, moving, milliseconds(5000))) << "and it resumes";
  // Only NaN odometry: every sample refused, so nothing fresh.
  const auto nan = driver.drive_until(true, false, stopped, milliseconds(2000));
  ASSERT_TRUE(nan) << "still driving on refused odometry";
  EXPECT_LE(*nan, 0.3);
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
  server.signal(SIGTERM);
  EXPECT_EQ(server.wait(5000), 0);
}

}  // namespace
}  // namespace conav::testing
