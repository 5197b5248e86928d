// TF over real Cyclone DDS participants on loopback, as tf2's broadcasters publish it.
#include "devices/dds/dds_tf_listener.h"

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <thread>

#include <gtest/gtest.h>

#include "tests/support/eventually.h"

#include "devices/dds/ros2_conversions.h"
#include "devices/dds/ros2_entities.h"
#include "devices/dds/tf_localized_base.h"
#include "ros2_messages.h"

namespace conav::devices::dds {
namespace {

using namespace std::chrono_literals;

using conav::testing::eventually;

/// A base whose odometry is given (the seam: its pose is not what TF localization uses).
class GivenOdometry final : public RobotBase {
 public:
  std::optional<Odometry> latest_odometry() override {
    return Odometry{{9, 9, 0}, 0.3, 0.1, std::chrono::steady_clock::now()};
  }
  void command_twist(double, double) override {}
};

/// tf2's side: a static broadcaster (reliable, transient local) and a dynamic one.
class Broadcaster {
 public:
  Broadcaster() {
    ::setenv("CYCLONEDDS_URI", "file://" CONAV_SOURCE_DIR "/deploy/cyclonedds.xml", 1);
    p_ = checked(dds_create_participant(DDS_DOMAIN_DEFAULT, nullptr, nullptr), "participant");
    dds_qos_t* q = dds_create_qos();
    dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
    dds_qset_durability(q, DDS_DURABILITY_TRANSIENT_LOCAL);
    dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 1);
    static_ = checked(
        dds_create_writer(p_, make_ros_topic(p_, &tf2_msgs_msg_dds__TFMessage__desc, "/tf_static"),
                          q, nullptr),
        "writer");
    dds_delete_qos(q);
    dynamic_ = make_ros_writer(p_, make_ros_topic(p_, &tf2_msgs_msg_dds__TFMessage__desc, "/tf"));
  }
  ~Broadcaster() { dds_delete(p_); }
  void send(bool is_static, const char* parent, const char* child, double x, double y, double yaw) {
    write_transform(is_static ? static_ : dynamic_, parent, child, x, y, yaw);
  }

 private:
  dds_entity_t p_ = 0, static_ = 0, dynamic_ = 0;
};

// Frames of this test's own, so no other test's TF is taken for ours.
const DdsTfListener::Frames kFrames{"t_map", "t_odom", "t_base"};

// Breaking it looks like: a static transform sent before the listener started never arriving
// (a volatile reader), the two composed the wrong way round, or a NaN transform acted on.
TEST(DdsTfTest, AStaticMapToOdomFromBeforeTheStartAndALiveOdomToBaseGiveTheMapPose) {
  Broadcaster tf2;
  tf2.send(true, "t_map", "t_odom", 2.0, 1.0, M_PI / 2);  // Before anyone listens.
  std::this_thread::sleep_for(100ms);
  TfLocalizedBase base(std::make_unique<GivenOdometry>(), std::make_unique<DdsTfListener>(kFrames),
                       1000ms, nullptr);
  ASSERT_TRUE(eventually([&] {
    tf2.send(false, "/t_odom", "t_base", 1.0, 0.0, 0.2);  // A leading '/' is tf2's too.
    return base.latest_odometry().has_value();
  }));
  const Odometry o = *base.latest_odometry();
  EXPECT_NEAR(o.pose.x, 2.0, 1e-9);
  EXPECT_NEAR(o.pose.y, 2.0, 1e-9);
  EXPECT_NEAR(o.pose.theta, M_PI / 2 + 0.2, 1e-9);
  EXPECT_EQ(o.speed_mps, 0.3) << "the base's own twist";
  ASSERT_TRUE(base.tf().map_odom()->is_static);
  const auto rejected = base.tf().rejected();
  tf2.send(false, "t_odom", "t_base", NAN, 0.0, 0.0);
  ASSERT_TRUE(eventually([&] { return base.tf().rejected() > rejected; }));
  EXPECT_NEAR(base.latest_odometry()->pose.y, 2.0, 1e-9) << "the NaN one was not used";
  const auto accepted = base.tf().accepted();
  tf2.send(false, "elsewhere", "t_base", 5.0, 5.0, 0.0);  // Not ours: ignored, not refused.
  std::this_thread::sleep_for(50ms);
  EXPECT_EQ(base.tf().rejected(), rejected + 1);
  EXPECT_EQ(base.tf().accepted(), accepted) << "another's frames are not taken";
}

TEST(DdsTfTest, AJumpOfMapToOdomIsOneRelocalization) {
  Broadcaster tf2;
  int told = 0;
  TfLocalizedBase base(
      std::make_unique<GivenOdometry>(),
      std::make_unique<DdsTfListener>(DdsTfListener::Frames{"j_map", "j_odom", "j_base"}), 1000ms,
      [&](double m, double) { told += m > 0.9 ? 1 : 0; });
  ASSERT_TRUE(eventually([&] {
    tf2.send(false, "j_map", "j_odom", 0.0, 0.0, 0.0);
    tf2.send(false, "j_odom", "j_base", 1.0, 0.0, 0.0);
    return base.latest_odometry().has_value();
  }));
  tf2.send(false, "j_map", "j_odom", 0.05, 0.0, 0.0);  // A correction, not a jump.
  ASSERT_TRUE(eventually([&] {
    base.latest_odometry();
    return std::abs(base.tf().map_odom()->pose.x - 0.05) < 1e-9;
  }));
  EXPECT_EQ(base.relocalizations(), 0U);
  EXPECT_EQ(base.latest_odometry()->relocalizations, 0U);
  tf2.send(false, "j_map", "j_odom", 1.05, 0.0, 0.0);  // Relocalized a metre away.
  ASSERT_TRUE(eventually([&] {
    base.latest_odometry();
    return base.relocalizations() == 1;
  }));
  EXPECT_EQ(told, 1);
  EXPECT_NEAR(base.latest_odometry()->pose.x, 2.05, 1e-9) << "the new pose is taken";
  EXPECT_EQ(base.latest_odometry()->relocalizations, 1U) << "what the session is told";
}

}  // namespace
}  // namespace conav::devices::dds
