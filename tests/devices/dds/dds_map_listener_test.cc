// The robot's map over real Cyclone DDS participants on loopback, as map_server publishes it.
#include "devices/dds/dds_map_listener.h"

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <thread>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "devices/dds/ros2_conversions.h"
#include "devices/dds/ros2_entities.h"
#include "ros2_messages.h"
#include "tests/support/eventually.h"

namespace conav::devices::dds {
namespace {

using conav::testing::eventually;
using ::testing::HasSubstr;

/// map_server's side: a transient-local writer.
class MapServer {
 public:
  explicit MapServer(const std::string& topic) {
    ::setenv("CYCLONEDDS_URI", "file://" CONAV_SOURCE_DIR "/deploy/cyclonedds.xml", 1);
    p_ = checked(dds_create_participant(DDS_DOMAIN_DEFAULT, nullptr, nullptr), "participant");
    w_ = make_map_writer(p_, make_ros_topic(p_, &nav_msgs_msg_dds__OccupancyGrid__desc, topic));
  }
  ~MapServer() { dds_delete(p_); }
  void publish(const nav_msgs_msg_dds__OccupancyGrid_& m) { dds_write(w_, &m); }

 private:
  dds_entity_t p_ = 0, w_ = 0;
};

geometry::OccupancyGrid lab() {
  geometry::OccupancyGrid g;
  g.width = 6;
  g.height = 3;
  g.resolution_m = 0.05;
  g.origin = {-1.5, 2.25, 0.3};
  g.cells = {0, 100, 255, 37, 0, 0, 100, 100, 0, 255, 255, 1, 0, 0, 0, 0, 99, 100};
  return g;
}

// Breaking it looks like: a map published before the robot started never arriving (a volatile
// reader), -1 read as anything but unknown, 0.05 m read as 0.0500000007, a malformed map used.
TEST(DdsMapTest, AMapPublishedBeforeTheRobotListensArrivesCellForCell) {
  MapServer server("/t_map_unit");
  const geometry::OccupancyGrid sent = lab();
  const std::string frame = "map";
  server.publish(to_ros(sent, frame));  // Before anyone listens.
  DdsMapListener listener("/t_map_unit");
  std::optional<geometry::OccupancyGrid> got;
  ASSERT_TRUE(eventually([&] { return (got = listener.take_latest()).has_value(); }));
  EXPECT_EQ(got->cells, sent.cells) << "-1 is 255, unknown";
  EXPECT_EQ(got->width, 6u);
  EXPECT_EQ(got->resolution_m, 0.05) << "float32's 0.05 read as the 0.05 it was";
  EXPECT_NEAR(got->origin.theta, 0.3, 1e-12);
  EXPECT_EQ(got->origin.x, -1.5);
  EXPECT_FALSE(listener.take_latest()) << "each map once";

  nav_msgs_msg_dds__OccupancyGrid_ short_data = to_ros(sent, frame);
  short_data.data._length = 5;
  server.publish(short_data);
  ASSERT_TRUE(eventually([&] { return listener.take_latest(), listener.rejected() == 1; }));
  EXPECT_THAT(listener.last_error(), HasSubstr("data has 5 cells, but 6 x 3 needs 18"));
  geometry::OccupancyGrid bad = sent;
  bad.cells[4] = 101;
  server.publish(to_ros(bad, frame));
  ASSERT_TRUE(eventually([&] { return listener.take_latest(), listener.rejected() == 2; }));
  EXPECT_THAT(listener.last_error(), HasSubstr("cell (4, 0) holds 101"));
  geometry::OccupancyGrid big = sent;
  big.resolution_m = NAN;
  server.publish(to_ros(big, frame));
  ASSERT_TRUE(eventually([&] { return listener.take_latest(), listener.rejected() == 3; }));
  EXPECT_THAT(listener.last_error(), HasSubstr("resolution"));
}

}  // namespace
}  // namespace conav::devices::dds
