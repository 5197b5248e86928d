// Real Cyclone DDS participants on loopback (deploy/cyclonedds.xml).
#include "devices/dds/dds_robot_base.h"

#include "devices/dds/dds_haptic_device.h"
#include "devices/dds/dds_laser_scanner.h"

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <thread>

#include <gtest/gtest.h>

#include "tests/support/eventually.h"

#include "devices/dds/ros2_conversions.h"
#include "devices/dds/ros2_entities.h"
#include "ros2_messages.h"

namespace conav::devices::dds {
namespace {

using namespace std::chrono_literals;

class DdsTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    ::setenv("CYCLONEDDS_URI", "file://" CONAV_SOURCE_DIR "/deploy/cyclonedds.xml", 1);
  }
};

using conav::testing::eventually;

TEST_F(DdsTest, ConversionsRoundTripYaw) {
  for (double yaw : {-3.0, -1.0, 0.0, 0.5, 2.9})
    EXPECT_NEAR(yaw_of(quaternion_of(yaw)), yaw, 1e-12);
  EXPECT_EQ(dds_topic_name("/odom"), "rt/odom");
  EXPECT_EQ(dds_topic_name("cmd_vel"), "rt/cmd_vel");
}

TEST_F(DdsTest, ReadsOdometryRefusesNaNAndWritesTwists) {
  DdsRobotBase base({.odom_topic = "/conav_test/odom", .cmd_vel_topic = "/conav_test/cmd_vel"});
  // A ROS-style publisher of Odometry and subscriber of Twist, on their own participant.
  const dds_entity_t p = dds_create_participant(DDS_DOMAIN_DEFAULT, nullptr, nullptr);
  ASSERT_GT(p, 0);
  const dds_entity_t odom_topic = dds_create_topic(p, &nav_msgs_msg_dds__Odometry__desc,
                                                   "rt/conav_test/odom", nullptr, nullptr);
  const dds_entity_t cmd_topic = dds_create_topic(p, &geometry_msgs_msg_dds__Twist__desc,
                                                  "rt/conav_test/cmd_vel", nullptr, nullptr);
  dds_qos_t* reliable = dds_create_qos();
  dds_qset_reliability(reliable, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
  dds_qset_history(reliable, DDS_HISTORY_KEEP_LAST, 10);
  const dds_entity_t odom_writer = dds_create_writer(p, odom_topic, reliable, nullptr);
  const dds_entity_t cmd_reader = dds_create_reader(p, cmd_topic, reliable, nullptr);
  dds_delete_qos(reliable);
  ASSERT_GT(odom_writer, 0);
  ASSERT_GT(cmd_reader, 0);

  nav_msgs_msg_dds__Odometry_ m{};
  m.header.frame_id = const_cast<char*>("odom");
  m.child_frame_id = const_cast<char*>("base_link");
  m.pose.pose.position.x = 1.5;
  m.pose.pose.position.y = -0.5;
  m.pose.pose.orientation = quaternion_of(0.7);
  m.twist.twist.linear.x = 0.3;
  // Publish until discovery has matched the base's reader and a sample has come through.
  ASSERT_TRUE(eventually([&] {
    dds_write(odom_writer, &m);
    return base.latest_odometry().has_value();
  }));
  const Odometry o = *base.latest_odometry();
  EXPECT_DOUBLE_EQ(o.pose.x, 1.5);
  EXPECT_DOUBLE_EQ(o.pose.y, -0.5);
  EXPECT_NEAR(o.pose.theta, 0.7, 1e-12);
  EXPECT_DOUBLE_EQ(o.speed_mps, 0.3);

  nav_msgs_msg_dds__Odometry_ bad = m;
  bad.pose.pose.position.x = NAN;
  const auto before = base.rejected();
  dds_write(odom_writer, &bad);
  ASSERT_TRUE(eventually([&] { return base.rejected() > before; }));
  EXPECT_DOUBLE_EQ(base.latest_odometry()->pose.x, 1.5) << "the NaN sample was not acted on";

  // Twists reach a ROS-style subscriber.
  geometry_msgs_msg_dds__Twist_ got{};
  bool received = false;
  ASSERT_TRUE(eventually([&] {
    base.command_twist(0.4, -0.2);
    void* samples[1] = {nullptr};
    dds_sample_info_t info[1];
    const dds_return_t n = dds_take(cmd_reader, samples, info, 1, 1);
    if (n > 0 && info[0].valid_data) {
      got = *static_cast<geometry_msgs_msg_dds__Twist_*>(samples[0]);
      received = true;
    }
    if (n > 0) dds_return_loan(cmd_reader, samples, n);
    return received;
  }));
  EXPECT_DOUBLE_EQ(got.linear.x, 0.4);
  EXPECT_DOUBLE_EQ(got.angular.z, -0.2);
  // A non-finite part goes out as zero, the finite part as it is.
  received = false;
  ASSERT_TRUE(eventually([&] {
    base.command_twist(NAN, 0.7);
    void* samples[1] = {nullptr};
    dds_sample_info_t info[1];
    const dds_return_t n = dds_take(cmd_reader, samples, info, 1, 1);
    if (n > 0 && info[0].valid_data) {
      got = *static_cast<geometry_msgs_msg_dds__Twist_*>(samples[0]);
      received = got.angular.z == 0.7;  // Not a twist still in flight from above.
    }
    if (n > 0) dds_return_loan(cmd_reader, samples, n);
    return received;
  }));
  EXPECT_EQ(got.linear.x, 0.0);
  dds_delete(p);
}

// Breaking it looks like: an unstamped Twist on a stamped base (a Jazzy controller never
// matches it, the robot never moves), a stamp of 0 (the controller judges it timed out), or a
// frame other than the base's.
TEST_F(DdsTest, AStampedBaseWritesTwistStampedStampedNowInTheBaseFrame) {
  // rmw_cyclonedds matches ROS 2 types by this name.
  EXPECT_STREQ(geometry_msgs_msg_dds__TwistStamped__desc.m_typename,
               "geometry_msgs::msg::dds_::TwistStamped_");
  DdsRobotBase base({.odom_topic = "/conav_test/stamped/odom",
                     .cmd_vel_topic = "/conav_test/stamped/cmd_vel",
                     .cmd_vel_type = CmdVelType::kTwistStamped,
                     .base_frame = "limo/base_link"});
  const dds_entity_t p = dds_create_participant(DDS_DOMAIN_DEFAULT, nullptr, nullptr);
  ASSERT_GT(p, 0);
  const dds_entity_t topic = dds_create_topic(p, &geometry_msgs_msg_dds__TwistStamped__desc,
                                              "rt/conav_test/stamped/cmd_vel", nullptr, nullptr);
  dds_qos_t* reliable = dds_create_qos();
  dds_qset_reliability(reliable, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
  const dds_entity_t reader = dds_create_reader(p, topic, reliable, nullptr);
  dds_delete_qos(reliable);
  ASSERT_GT(reader, 0);
  double v = 0.0, w = 0.0, age_s = 1e9;
  std::string frame;
  ASSERT_TRUE(eventually([&] {
    base.command_twist(0.25, 0.5);
    return take_each<geometry_msgs_msg_dds__TwistStamped_>(reader, [&](const auto& t) {
             v = t.twist.linear.x;
             w = t.twist.angular.z;
             frame = t.header.frame_id;
             age_s = stamp_age_s(t.header.stamp);
           }) > 0;
  }));
  EXPECT_DOUBLE_EQ(v, 0.25);
  EXPECT_DOUBLE_EQ(w, 0.5);
  EXPECT_EQ(frame, "limo/base_link");
  EXPECT_GE(age_s, -0.1);  // Stamped on the system clock, as the robot's ROS 2 nodes are.
  EXPECT_LT(age_s, 5.0);
  dds_delete(p);
}

TEST_F(DdsTest, HapticDeviceReadsTheStylusRefusesNaNAndWritesForces) {
  DdsHapticDevice device("/conav_test/phantom/pose", "/conav_test/phantom/force_feedback");
  const dds_entity_t p = dds_create_participant(DDS_DOMAIN_DEFAULT, nullptr, nullptr);
  ASSERT_GT(p, 0);
  const dds_entity_t pose_topic = dds_create_topic(p, &geometry_msgs_msg_dds__PoseStamped__desc,
                                                   "rt/conav_test/phantom/pose", nullptr, nullptr);
  const dds_entity_t force_topic =
      dds_create_topic(p, &geometry_msgs_msg_dds__WrenchStamped__desc,
                       "rt/conav_test/phantom/force_feedback", nullptr, nullptr);
  dds_qos_t* reliable = dds_create_qos();
  dds_qset_reliability(reliable, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
  dds_qset_history(reliable, DDS_HISTORY_KEEP_LAST, 10);
  const dds_entity_t pose_writer = dds_create_writer(p, pose_topic, reliable, nullptr);
  const dds_entity_t force_reader = dds_create_reader(p, force_topic, reliable, nullptr);
  dds_delete_qos(reliable);
  geometry_msgs_msg_dds__PoseStamped_ m{};
  m.header.frame_id = const_cast<char*>("stylus");
  m.pose.position.x = 0.02;
  m.pose.position.y = -0.01;
  m.pose.orientation.w = 1.0;
  ASSERT_TRUE(eventually([&] {
    dds_write(pose_writer, &m);
    return device.latest_sample().has_value();
  }));
  EXPECT_EQ(device.latest_sample()->position_m, Eigen::Vector3d(0.02, -0.01, 0.0));
  geometry_msgs_msg_dds__PoseStamped_ bad = m;
  bad.pose.position.y = NAN;
  const auto before = device.rejected();
  dds_write(pose_writer, &bad);
  ASSERT_TRUE(eventually([&] { return device.rejected() > before; }));
  EXPECT_EQ(device.latest_sample()->position_m.y(), -0.01) << "the NaN pose was not acted on";
  geometry_msgs_msg_dds__WrenchStamped_ got{};
  bool received = false;
  ASSERT_TRUE(eventually([&] {
    device.command_force({1.0, -2.0, 0.0});
    void* samples[1] = {nullptr};
    dds_sample_info_t info[1];
    const dds_return_t n = dds_take(force_reader, samples, info, 1, 1);
    if (n > 0 && info[0].valid_data) {
      got = *static_cast<geometry_msgs_msg_dds__WrenchStamped_*>(samples[0]);
      received = true;
    }
    if (n > 0) dds_return_loan(force_reader, samples, n);
    return received;
  }));
  EXPECT_DOUBLE_EQ(got.wrench.force.x, 1.0);
  EXPECT_DOUBLE_EQ(got.wrench.force.y, -2.0);
  // Stamped by the clock ROS 2 uses (the system clock), not left at 0.
  const double now_s =
      std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
  EXPECT_NEAR(got.header.stamp.sec + 1e-9 * got.header.stamp.nanosec, now_s, 5.0);
  dds_delete(p);
}

TEST_F(DdsTest, LaserScannerReadsScansAndRefusesUnusableGeometry) {
  DdsLaserScanner scanner("/conav_test/scan");
  // A lidar driver's publisher: best effort (sensor-data QoS), on its own participant.
  const dds_entity_t p = dds_create_participant(DDS_DOMAIN_DEFAULT, nullptr, nullptr);
  ASSERT_GT(p, 0);
  const dds_entity_t topic = dds_create_topic(p, &sensor_msgs_msg_dds__LaserScan__desc,
                                              "rt/conav_test/scan", nullptr, nullptr);
  dds_qos_t* best_effort = dds_create_qos();
  dds_qset_reliability(best_effort, DDS_RELIABILITY_BEST_EFFORT, 0);
  const dds_entity_t writer = dds_create_writer(p, topic, best_effort, nullptr);
  dds_delete_qos(best_effort);
  ASSERT_GT(writer, 0);

  sensing::LaserScan scan;
  scan.angle_min_rad = -1.0;
  scan.angle_increment_rad = 0.5;
  scan.range_min_m = 0.1;
  scan.range_max_m = 8.0;
  scan.ranges_m = {1.0F, 2.0F, NAN, INFINITY, 3.5F};  // No return is not a bad scan.
  const sensor_msgs_msg_dds__LaserScan_ good = to_ros(scan, 0.1);
  EXPECT_FLOAT_EQ(good.angle_max, 1.0F);
  sensor_msgs_msg_dds__LaserScan_ no_step = good, inverted = good, nan_limit = good;
  no_step.angle_increment = 0.0F;
  inverted.range_min = 9.0F;
  nan_limit.range_max = NAN;
  // Best effort may lose a sample: publish the three bad ones and the good one until all
  // have been seen at least once.
  ASSERT_TRUE(eventually([&] {
    const sensor_msgs_msg_dds__LaserScan_* const all[] = {&no_step, &inverted, &nan_limit, &good};
    for (const auto* m : all) dds_write(writer, m);
    return scanner.accepted() > 0 && scanner.rejected() >= 3;
  }));
  const auto got = scanner.wait_newer(0, 1000ms);
  ASSERT_TRUE(got.has_value());
  EXPECT_GE(got->seq, 1u);
  EXPECT_FLOAT_EQ(static_cast<float>(got->scan.angle_min_rad), -1.0F);
  EXPECT_FLOAT_EQ(static_cast<float>(got->scan.angle_increment_rad), 0.5F);
  ASSERT_EQ(got->scan.ranges_m.size(), 5u);
  EXPECT_EQ(got->scan.ranges_m[4], 3.5F);
  EXPECT_TRUE(std::isnan(got->scan.ranges_m[2]));
  // Nothing newer than the latest (once what was in flight has landed): the wait times out.
  std::this_thread::sleep_for(200ms);
  EXPECT_FALSE(scanner.wait_newer(scanner.accepted(), 50ms).has_value());
  dds_delete(p);
}

}  // namespace
}  // namespace conav::devices::dds
