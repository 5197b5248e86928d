#include "server/mcap/replay.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "conav/v1/conav.pb.h"
#include "proto/convert/geometry_wire.h"
#include "server/core/guidance/obstacle.h"
#include "server/mcap/recording_topics.h"
#include "server/mcap/ros2_profile_writer.h"
#include "server/mcap/ros2_reading.h"

namespace conav::mcap {
namespace {

Spread spread(std::vector<double> v) {
  Spread s;
  s.n = v.size();
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  double sum = 0;
  for (const double x : v) sum += x;
  const auto at = [&](double q) {
    return v[std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())))];
  };
  s.mean = sum / static_cast<double>(v.size());
  s.p50 = at(0.50);
  s.p95 = at(0.95);
  s.p99 = at(0.99);
  s.max = v.back();
  return s;
}

nlohmann::json spread_json(const Spread& s) {
  return {{"n", s.n},     {"mean", s.mean}, {"p50", s.p50},
          {"p95", s.p95}, {"p99", s.p99},   {"max", s.max}};
}

template <class M>
M decode(const McapFile::Message& m, const std::string& topic) {
  M out;
  if (!out.ParseFromString(m.data)) {
    throw std::runtime_error("a " + topic + " message does not decode as " +
                             M::descriptor()->full_name());
  }
  return out;
}

std::optional<Eigen::Vector2d> pose_of(const StringMap& meta, const std::string& key) {
  const auto it = meta.find(key);
  if (it == meta.end()) return std::nullopt;
  std::istringstream in(it->second);
  double x = 0, y = 0;
  if (!(in >> x >> y)) return std::nullopt;
  return Eigen::Vector2d(x, y);
}

std::vector<geometry::Pose2> poses(const google::protobuf::RepeatedPtrField<v1::Pose2D>& ps) {
  std::vector<geometry::Pose2> out;
  out.reserve(static_cast<std::size_t>(ps.size()));
  for (const v1::Pose2D& p : ps) out.push_back({p.x_m(), p.y_m(), p.theta_rad()});
  return out;
}

}  // namespace

nlohmann::json ReplaySummary::to_json() const {
  return {{"session_id", session_id},
          {"profile", profile},
          {"complete", complete},
          {"duration_s", duration_s},
          {"time_to_goal_s", time_to_goal_s ? nlohmann::json(*time_to_goal_s) : nlohmann::json()},
          {"min_clearance_m",
           std::isfinite(min_clearance_m) ? nlohmann::json(min_clearance_m) : nlohmann::json()},
          {"new_paths", new_paths},
          {"rejected", rejected},
          {"qp_infeasible", qp_infeasible},
          {"force_limited", force_limited},
          {"force_n", spread_json(force_n)},
          {"round_trip_ms", spread_json(round_trip_ms)},
          {"compute_us", spread_json(compute_us)},
          {"messages", messages}};
}

Replay replay(const McapFile& f) {
  if (f.profile == "ros2") {
    Replay r = replay(conav_messages_of_ros2(f));
    ReplaySummary& s = r.summary;
    s.profile = "ros2";
    s.messages.clear();
    for (const McapFile::Message& m : f.messages) {
      if (const auto ch = f.channels.find(m.channel_id); ch != f.channels.end()) {
        ++s.messages[ch->second.topic];
      }
    }
    const std::size_t paths = s.messages.count(kRos2PathTopic) ? s.messages[kRos2PathTopic] : 0;
    s.new_paths = paths > 0 ? paths - 1 : 0;
    s.compute_us = {};  // Not in the file: the replies' zeros are no measurement.
    return r;
  }
  std::map<std::uint16_t, std::string> topics;
  for (const auto& [id, ch] : f.channels) topics[id] = ch.topic;
  std::uint16_t any = 0;
  if (!f.channel(kGuidanceTopic, &any) && !f.channel(kSnapshotTopic, &any)) {
    throw std::runtime_error("not a conav recording: it has no " + std::string(kGuidanceTopic) +
                             " or " + kSnapshotTopic + " channel");
  }
  Replay r;
  ReplaySummary& s = r.summary;
  s.complete = f.complete;
  const auto meta = f.metadata.find("conav.session");
  StringMap session_meta = meta == f.metadata.end() ? StringMap{} : meta->second;
  s.session_id = session_meta.count("session_id") ? session_meta["session_id"] : "";
  r.scene.start = pose_of(session_meta, "start");
  r.scene.goal = pose_of(session_meta, "goal");
  if (session_meta.count("d_safe_m2")) r.scene.d_safe_m2 = std::stod(session_meta["d_safe_m2"]);

  std::vector<guidance::MovingCircle> given, sensed;
  std::vector<double> forces, round_trips, computes;
  report::TimeSeries force{"|F| (N)", {}}, speed{"speed (m/s)", {}},
      clearance{"clearance: robot centre to nearest obstacle edge (m)", {}},
      rtt{"station round trip (ms)", {}};
  std::optional<std::uint64_t> first, last, first_command;
  s.min_clearance_m = std::numeric_limits<double>::infinity();
  for (const McapFile::Message& m : f.messages) {
    const std::string& topic = topics[m.channel_id];
    ++s.messages[topic];
    first = first ? std::min(*first, m.log_time_ns) : m.log_time_ns;
    last = last ? std::max(*last, m.log_time_ns) : m.log_time_ns;
  }
  const double t0 = first ? static_cast<double>(*first) * 1e-9 : 0.0;
  for (const McapFile::Message& m : f.messages) {
    const std::string& topic = topics[m.channel_id];
    const double t = static_cast<double>(m.log_time_ns) * 1e-9 - t0;
    if (topic == kMapTopic) {
      r.scene.map = convert::from_proto(decode<v1::Map>(m, topic));
    } else if (topic == kTreeTopic) {
      const auto tree = decode<v1::TreeResponse>(m, topic);
      r.scene.tree_edges.clear();
      for (const v1::TreeNode& n : tree.nodes()) {
        if (n.edge_size() > 0) r.scene.tree_edges.push_back(poses(n.edge()));
      }
      if (r.scene.path.empty()) r.scene.path = poses(tree.path());
    } else if (topic == kPathTopic) {
      const auto path = decode<v1::TreeResponse>(m, topic);
      if (path.path_size() > 0) r.scene.path = poses(path.path());
    } else if (topic == kObstaclesTopic) {
      const auto o = decode<v1::UpdateObstaclesRequest>(m, topic);
      auto& set = o.sensed() ? sensed : given;
      set.clear();
      for (const v1::DynamicObstacle& d : o.obstacles()) {
        set.push_back({{d.circle().x_m(), d.circle().y_m()}, d.circle().radius_m(), {0, 0}});
      }
    } else if (topic == kPilotCommandTopic) {
      const auto c = decode<v1::PilotCommand>(m, topic);
      if (!first_command) first_command = m.log_time_ns;
      if (c.predict_s() > 0) {
        round_trips.push_back(1e3 * c.predict_s());
        rtt.samples.emplace_back(t, 1e3 * c.predict_s());
      }
    } else if (topic == kGuidanceTopic) {
      const auto g = decode<v1::GuidanceReply>(m, topic);
      const double f_n = std::hypot(g.force_n().x(), g.force_n().y());
      forces.push_back(f_n);
      force.samples.emplace_back(t, f_n);
      computes.push_back(g.compute_time_us());
      s.rejected += g.rejected();
      s.qp_infeasible += g.qp_infeasible();
      s.force_limited += g.force_limited();
      if (g.at_goal() && !s.time_to_goal_s && first_command) {
        s.time_to_goal_s = static_cast<double>(m.log_time_ns - *first_command) * 1e-9;
      }
    } else if (topic == kRobotStateTopic) {
      const auto st = decode<v1::RobotState>(m, topic);
      const Eigen::Vector2d p(st.pose().x_m(), st.pose().y_m());
      r.scene.track.push_back({p.x(), p.y(), st.pose().theta_rad()});
      speed.samples.emplace_back(t, std::abs(st.speed_mps()));
      // The map's circles and its grid's blocking cells (a lower bound within a cell's
      // diagonal: DistanceField::clearance_m), then what was given and sensed.
      double c = geometry::obstacle_clearance_m(r.scene.map, p);
      for (const auto* set : {&given, &sensed}) {
        for (const guidance::MovingCircle& o : *set) {
          c = std::min(c, (p - o.center).norm() - o.radius_m);
        }
      }
      if (std::isfinite(c)) {
        s.min_clearance_m = std::min(s.min_clearance_m, c);
        clearance.samples.emplace_back(t, c);
      }
    } else if (topic == kSnapshotTopic) {
      const auto snap = decode<v1::SessionSnapshot>(m, topic);
      for (const std::string& e : snap.events()) s.new_paths += e.rfind("new path", 0) == 0;
    } else if (topic == kDriveTopic) {
      (void)decode<v1::DriveCommand>(m, topic);  // Counted; decoded to be sure it is one.
    }
  }
  s.duration_s = first ? static_cast<double>(*last - *first) * 1e-9 : 0.0;
  s.force_n = spread(forces);
  s.round_trip_ms = spread(round_trips);
  s.compute_us = spread(computes);
  r.plots = {force, speed, clearance, rtt};
  return r;
}

}  // namespace conav::mcap
