#include "server/mcap/ros2_reading.h"

#include <cmath>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "conav/v1/conav.pb.h"
#include "foxglove/CompressedImage.pb.h"
#include "server/mcap/recording_topics.h"
#include "server/mcap/ros2_messages.h"
#include "server/mcap/ros2_profile_writer.h"

namespace conav::mcap {
namespace {

using namespace ros2;

void set(v1::Pose2D* out, const Pose& p) {
  out->set_x_m(p.x);
  out->set_y_m(p.y);
  out->set_theta_rad(p.yaw);
}

}  // namespace

McapFile conav_messages_of_ros2(const McapFile& in) {
  McapFile out;
  out.profile = "";
  out.library = in.library;
  out.metadata = in.metadata;
  out.complete = in.complete;
  out.chunks = in.chunks;
  for (std::size_t i = 0; i < kTopicCount; ++i) {
    McapFile::Channel c;
    c.topic = kTopicNames[i];
    c.message_encoding = "protobuf";
    out.channels[static_cast<std::uint16_t>(i)] = c;
  }
  std::optional<std::pair<double, double>> goal;
  double tolerance = 0;
  if (const auto m = in.metadata.find("conav.session"); m != in.metadata.end()) {
    const auto g = m->second.find("goal");
    const auto t = m->second.find("goal_tolerance_m");
    std::istringstream gs(g == m->second.end() ? "" : g->second);
    double x = 0, y = 0;
    if (gs >> x >> y && t != m->second.end()) {
      goal = {x, y};
      tolerance = std::stod(t->second);
    }
  }
  auto emit = [&](Topic topic, const McapFile::Message& from, const google::protobuf::Message& m) {
    McapFile::Message msg;
    msg.channel_id = static_cast<std::uint16_t>(topic);
    msg.log_time_ns = from.log_time_ns;
    msg.publish_time_ns = from.publish_time_ns;
    msg.data = m.SerializeAsString();
    out.messages.push_back(std::move(msg));
  };
  v1::Map map;
  std::string map_sent;
  bool at_goal = false;
  Pose laser;  // The latest map -> laser on /tf: where the next /scan was taken.
  for (const McapFile::Message& m : in.messages) {
    const auto ch = in.channels.find(m.channel_id);
    if (ch == in.channels.end()) continue;
    const std::string& topic = ch->second.topic;
    try {
      if (topic == kRos2OdomTopic) {
        const Odometry o = decode_odometry(m.data);
        v1::RobotState s;
        set(s.mutable_pose(), o.pose);
        s.set_speed_mps(o.linear_x);
        s.set_yaw_rate_radps(o.angular_z);
        at_goal = goal && std::hypot(o.pose.x - goal->first, o.pose.y - goal->second) < tolerance;
        emit(Topic::kRobotState, m, s);
      } else if (topic == kRos2CmdVelTopic) {
        const auto& schema = in.schemas.at(ch->second.schema_id).name;
        const Twist t = schema == "geometry_msgs/msg/TwistStamped"
                            ? decode_twist_stamped(m.data).twist
                            : decode_twist(m.data);
        v1::DriveCommand d;
        d.set_speed_mps(t.linear_x);
        d.set_yaw_rate_radps(t.angular_z);
        emit(Topic::kDrive, m, d);
      } else if (topic == kRos2PilotTopic) {
        const TwistStamped t = decode_twist_stamped(m.data);
        v1::PilotCommand c;
        if (t.header.frame_id == kRos2MapFrame) {
          c.mutable_velocity_mps()->set_x(t.twist.linear_x);
          c.mutable_velocity_mps()->set_y(t.twist.linear_y);
        } else {
          c.set_speed_mps(t.twist.linear_x);
          c.set_yaw_rate_radps(t.twist.angular_z);
        }
        emit(Topic::kPilotCommand, m, c);
      } else if (topic == kRos2ForceTopic) {
        const WrenchStamped w = decode_wrench_stamped(m.data);
        v1::GuidanceReply g;
        g.mutable_force_n()->set_x(w.force_x);
        g.mutable_force_n()->set_y(w.force_y);
        g.set_at_goal(at_goal);
        emit(Topic::kGuidance, m, g);
      } else if (topic == kRos2PathTopic) {
        v1::TreeResponse p;
        for (const Pose& q : decode_path(m.data).poses) set(p.add_path(), q);
        emit(Topic::kPath, m, p);
      } else if (topic == kRos2TreeTopic) {
        v1::TreeResponse t;
        for (const Marker& k : decode_markers(m.data)) {
          for (std::size_t i = 0; i + 1 < k.points.size(); i += 2) {
            v1::TreeNode* n = t.add_nodes();
            for (const Point& p : {k.points[i], k.points[i + 1]}) {
              v1::Pose2D* e = n->add_edge();
              e->set_x_m(p.x);
              e->set_y_m(p.y);
            }
          }
        }
        emit(Topic::kTree, m, t);
      } else if (topic == kRos2TfTopic) {
        for (const Transform& t : decode_tf(m.data)) {
          if (t.child_frame_id == kRos2LaserFrame) laser = t.pose;
        }
      } else if (topic == kRos2ScanTopic) {
        const LaserScan l = decode_laser_scan(m.data);
        v1::LaserScan scan;
        scan.set_stamp_s(static_cast<double>(l.header.stamp_ns) * 1e-9);
        set(scan.mutable_laser_pose(), laser);
        scan.set_angle_min_rad(l.angle_min);
        scan.set_angle_increment_rad(l.angle_increment);
        scan.set_range_min_m(l.range_min);
        scan.set_range_max_m(l.range_max);
        scan.mutable_ranges_m()->Assign(l.ranges.begin(), l.ranges.end());
        emit(Topic::kScan, m, scan);
      } else if (topic == kRos2CameraTopic) {
        const CompressedImage c = decode_compressed_image(m.data);
        foxglove::CompressedImage image;
        image.mutable_timestamp()->set_seconds(
            static_cast<std::int64_t>(c.header.stamp_ns / 1'000'000'000));
        image.mutable_timestamp()->set_nanos(
            static_cast<std::int32_t>(c.header.stamp_ns % 1'000'000'000));
        image.set_frame_id(c.header.frame_id);
        image.set_format(c.format);
        image.set_data(c.data);
        emit(Topic::kCamera, m, image);
      } else if (topic == kRos2MapTopic) {
        const OccupancyGrid g = decode_occupancy_grid(m.data);
        v1::OccupancyGrid* grid = map.mutable_grid();
        grid->set_width(g.width);
        grid->set_height(g.height);
        grid->set_resolution_m(g.resolution);
        set(grid->mutable_origin(), g.origin);
        grid->set_cells(g.data);
        if (const auto s = in.metadata.find("conav.session"); s != in.metadata.end()) {
          grid->set_unknown_free(s->second.count("unknown_free") &&
                                 s->second.at("unknown_free") == "true");
        }
      } else if (topic == kRos2ObstaclesTopic) {
        v1::UpdateObstaclesRequest given, sensed;
        sensed.set_sensed(true);
        map.clear_obstacles();
        for (const Marker& k : decode_markers(m.data)) {
          if (k.ns == kBoundsNs && !k.points.empty()) {
            double x0 = k.points[0].x, x1 = x0, y0 = k.points[0].y, y1 = y0;
            for (const Point& p : k.points) {
              x0 = std::min(x0, p.x), x1 = std::max(x1, p.x);
              y0 = std::min(y0, p.y), y1 = std::max(y1, p.y);
            }
            map.set_x_min_m(x0), map.set_x_max_m(x1), map.set_y_min_m(y0), map.set_y_max_m(y1);
          } else if (k.type == Marker::kCylinder) {
            v1::Circle c;
            c.set_x_m(k.pose.x);
            c.set_y_m(k.pose.y);
            c.set_radius_m(k.scale.x / 2);
            if (k.ns == kMapNs) {
              *map.add_obstacles() = c;
            } else {
              v1::DynamicObstacle* d = (k.ns == kSensedNs ? sensed : given).add_obstacles();
              d->set_id(static_cast<std::uint32_t>(k.id));
              *d->mutable_circle() = c;
            }
          }
        }
        if (std::string now = map.SerializeAsString(); now != map_sent) {
          emit(Topic::kMap, m, map);
          map_sent = std::move(now);
        }
        emit(Topic::kObstacles, m, given);
        emit(Topic::kObstacles, m, sensed);
      }
    } catch (const std::exception& e) {
      throw std::runtime_error("a " + topic + " message does not decode: " + e.what());
    }
  }
  return out;
}

}  // namespace conav::mcap
