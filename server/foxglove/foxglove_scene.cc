#include "server/foxglove/foxglove_scene.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace conav::foxglove_ws {
namespace {

void set_time(google::protobuf::Timestamp* t, std::uint64_t ns) {
  t->set_seconds(static_cast<std::int64_t>(ns / 1'000'000'000));
  t->set_nanos(static_cast<std::int32_t>(ns % 1'000'000'000));
}
void set_pose(foxglove::Pose* p, double x, double y, double z, double yaw) {
  p->mutable_position()->set_x(x);
  p->mutable_position()->set_y(y);
  p->mutable_position()->set_z(z);
  p->mutable_orientation()->set_z(std::sin(yaw / 2));
  p->mutable_orientation()->set_w(std::cos(yaw / 2));
}
void set_color(foxglove::Color* c, double r, double g, double b, double a) {
  c->set_r(r), c->set_g(g), c->set_b(b), c->set_a(a);
}
foxglove::SceneEntity* entity(foxglove::SceneUpdate& u, const session::Session& s, const char* name,
                              std::uint64_t ns) {
  foxglove::SceneEntity* e = u.add_entities();
  set_time(e->mutable_timestamp(), ns);
  e->set_frame_id("map");
  e->set_id(s.id() + "/" + name);
  return e;
}
void cylinder(foxglove::SceneEntity* e, Eigen::Vector2d c, double radius, double height,
              std::array<double, 4> rgba) {
  foxglove::CylinderPrimitive* p = e->add_cylinders();
  set_pose(p->mutable_pose(), c.x(), c.y(), height / 2, 0);
  p->mutable_size()->set_x(2 * radius);
  p->mutable_size()->set_y(2 * radius);
  p->mutable_size()->set_z(height);
  p->set_bottom_scale(1);
  p->set_top_scale(1);
  set_color(p->mutable_color(), rgba[0], rgba[1], rgba[2], rgba[3]);
}
void ring(foxglove::SceneEntity* e, Eigen::Vector2d c, double radius) {
  foxglove::LinePrimitive* l = e->add_lines();
  l->set_type(foxglove::LinePrimitive::LINE_LOOP);
  set_pose(l->mutable_pose(), 0, 0, 0, 0);
  l->set_thickness(0.02);
  set_color(l->mutable_color(), 0.85, 0.1, 0.1, 1);
  for (int i = 0; i < 48; ++i) {
    const double a = 2 * M_PI * i / 48;
    foxglove::Point3* p = l->add_points();
    p->set_x(c.x() + radius * std::cos(a));
    p->set_y(c.y() + radius * std::sin(a));
  }
}
/// The ring the page draws: the CBF's h = 0 circle, sqrt(r^2 + d_safe).
double ring_radius(const session::Session& s, double r) {
  return std::sqrt(r * r + std::max(0.0, s.settings().guidance.cbf.d_safe_m2));
}
void add_path(foxglove::SceneUpdate& u, const session::Session& s, std::uint64_t ns) {
  foxglove::LinePrimitive* l = entity(u, s, "path", ns)->add_lines();
  l->set_type(foxglove::LinePrimitive::LINE_STRIP);
  set_pose(l->mutable_pose(), 0, 0, 0.02, 0);
  l->set_thickness(0.04);
  set_color(l->mutable_color(), 0.1, 0.1, 0.1, 1);
  for (const geometry::Pose2& p : s.current_path()) {
    foxglove::Point3* q = l->add_points();
    q->set_x(p.x), q->set_y(p.y);
  }
}
void add_tree(foxglove::SceneUpdate& u, const session::Session& s, std::uint64_t ns) {
  const auto tree = s.tree();
  if (!tree) return;
  foxglove::LinePrimitive* l = entity(u, s, "tree", ns)->add_lines();
  l->set_type(foxglove::LinePrimitive::LINE_LIST);
  set_pose(l->mutable_pose(), 0, 0, 0.01, 0);
  l->set_thickness(0.01);
  set_color(l->mutable_color(), 0.2, 0.4, 0.9, 0.25);  // Faint: the background.
  for (const planning::TreeNode& n : tree->tree().nodes()) {
    for (std::size_t i = 1; i < n.edge.size(); ++i) {
      for (const geometry::Pose2& p : {n.edge[i - 1], n.edge[i]}) {
        foxglove::Point3* q = l->add_points();
        q->set_x(p.x), q->set_y(p.y);
      }
    }
  }
}
void add_live(foxglove::SceneUpdate& u, const session::Session& s, const session::Snapshot& snap,
              std::uint64_t ns) {
  foxglove::SceneEntity* e = entity(u, s, "live", ns);
  for (const auto& [id, o] : snap.obstacles) {
    cylinder(e, o.center, o.radius_m, 0.5, {0.9, 0.5, 0.1, 1});
    ring(e, o.center, ring_radius(s, o.radius_m));
  }
  for (const auto& [id, o] : snap.sensed)
    cylinder(e, o.center, o.radius_m, 0.3, {0.8, 0.1, 0.1, 0.8});
  foxglove::SpherePrimitive* g = e->add_spheres();
  set_pose(g->mutable_pose(), snap.temp_goal_m.x(), snap.temp_goal_m.y(), 0.05, 0);
  g->mutable_size()->set_x(0.1), g->mutable_size()->set_y(0.1), g->mutable_size()->set_z(0.1);
  set_color(g->mutable_color(), 0.1, 0.7, 0.2, 1);
}

}  // namespace

std::string base_frame(const session::Session& s) { return s.id() + "/base_link"; }

foxglove::SceneUpdate full_scene(const session::Session& s, const session::Snapshot& snap,
                                 std::uint64_t ns) {
  foxglove::SceneUpdate u;
  const geometry::Map& map = s.scenario().map;
  foxglove::SceneEntity* m = entity(u, s, "map", ns);
  foxglove::LinePrimitive* bounds = m->add_lines();
  bounds->set_type(foxglove::LinePrimitive::LINE_LOOP);
  set_pose(bounds->mutable_pose(), 0, 0, 0, 0);
  bounds->set_thickness(0.03);
  set_color(bounds->mutable_color(), 0.2, 0.2, 0.2, 1);
  for (const auto& [x, y] : {std::pair{map.bounds.x_min, map.bounds.y_min},
                             {map.bounds.x_max, map.bounds.y_min},
                             {map.bounds.x_max, map.bounds.y_max},
                             {map.bounds.x_min, map.bounds.y_max}}) {
    foxglove::Point3* p = bounds->add_points();
    p->set_x(x), p->set_y(y);
  }
  for (const geometry::Circle& c : map.obstacles) {
    cylinder(m, c.center, c.radius_m, 0.5, {0.45, 0.45, 0.45, 1});
    ring(m, c.center, ring_radius(s, c.radius_m));
  }
  if (map.grid) {
    // Each row's runs of blocking cells as one cube: a few thousand for an office floor.
    const geometry::OccupancyGrid& g = map.grid->grid();
    for (std::uint32_t y = 0; y < g.height; ++y) {
      for (std::uint32_t x = 0; x < g.width;) {
        if (!g.blocks(g.cells[g.index(x, y)])) {
          ++x;
          continue;
        }
        std::uint32_t end = x;
        while (end < g.width && g.blocks(g.cells[g.index(end, y)])) ++end;
        const Eigen::Vector2d a = g.centre(x, y), b = g.centre(end - 1, y);
        foxglove::CubePrimitive* c = m->add_cubes();
        set_pose(c->mutable_pose(), (a.x() + b.x()) / 2, (a.y() + b.y()) / 2, 0.25, g.origin.theta);
        c->mutable_size()->set_x((end - x) * g.resolution_m);
        c->mutable_size()->set_y(g.resolution_m);
        c->mutable_size()->set_z(0.5);
        set_color(c->mutable_color(), 0.3, 0.3, 0.3, 1);
        x = end;
      }
    }
  }
  const auto marker = [&](const geometry::Pose2& p, std::array<double, 4> rgba) {
    foxglove::SpherePrimitive* q = m->add_spheres();
    set_pose(q->mutable_pose(), p.x, p.y, 0.05, 0);
    q->mutable_size()->set_x(0.2), q->mutable_size()->set_y(0.2), q->mutable_size()->set_z(0.2);
    set_color(q->mutable_color(), rgba[0], rgba[1], rgba[2], rgba[3]);
  };
  marker(s.scenario().start, {0.1, 0.3, 0.9, 1});
  marker(s.scenario().goal, {0.9, 0.1, 0.1, 1});
  add_tree(u, s, ns);
  add_path(u, s, ns);
  add_live(u, s, snap, ns);
  return u;
}

foxglove::SceneUpdate scene_changes(const session::Session& s, const session::Snapshot& snap,
                                    std::uint64_t ns, bool with_path, bool with_tree) {
  foxglove::SceneUpdate u;
  if (with_tree) add_tree(u, s, ns);
  if (with_path) add_path(u, s, ns);
  add_live(u, s, snap, ns);
  return u;
}

std::string live_entity_key(const session::Snapshot& snap) {
  std::string key;
  const auto put = [&](double v) { key.append(reinterpret_cast<const char*>(&v), sizeof v); };
  for (const auto* set : {&snap.obstacles, &snap.sensed}) {
    for (const auto& [id, o] : *set) put(o.center.x()), put(o.center.y()), put(o.radius_m);
    put(NAN);
  }
  put(snap.temp_goal_m.x()), put(snap.temp_goal_m.y());
  return key;
}

foxglove::PoseInFrame robot_pose(const session::Snapshot& snap, std::uint64_t ns) {
  foxglove::PoseInFrame p;
  set_time(p.mutable_timestamp(), ns);
  p.set_frame_id("map");
  const geometry::Pose2& r = snap.info.robot_pose;
  set_pose(p.mutable_pose(), r.x, r.y, 0, r.theta);
  return p;
}

foxglove::FrameTransforms robot_transform(const session::Session& s, const session::Snapshot& snap,
                                          std::uint64_t ns) {
  foxglove::FrameTransforms t;
  foxglove::FrameTransform* f = t.add_transforms();
  set_time(f->mutable_timestamp(), ns);
  f->set_parent_frame_id("map");
  f->set_child_frame_id(base_frame(s));
  const geometry::Pose2& r = snap.info.robot_pose;
  f->mutable_translation()->set_x(r.x);
  f->mutable_translation()->set_y(r.y);
  f->mutable_rotation()->set_z(std::sin(r.theta / 2));
  f->mutable_rotation()->set_w(std::cos(r.theta / 2));
  return t;
}

foxglove::SceneUpdate force_arrow(const session::Session& s, const session::Snapshot& snap,
                                  std::uint64_t ns) {
  foxglove::SceneUpdate u;
  foxglove::SceneEntity* e = entity(u, s, "force", ns);
  const double f = snap.force_n.norm();
  if (f > 1e-9) {
    foxglove::ArrowPrimitive* a = e->add_arrows();
    const geometry::Pose2& r = snap.info.robot_pose;
    set_pose(a->mutable_pose(), r.x, r.y, 0.6, std::atan2(snap.force_n.y(), snap.force_n.x()));
    const double length = f / 10.0;
    a->set_shaft_length(0.8 * length);
    a->set_head_length(0.2 * length);
    a->set_shaft_diameter(0.04);
    a->set_head_diameter(0.1);
    set_color(a->mutable_color(), 0.6, 0.1, 0.8, 1);
  }
  return u;
}

foxglove::LaserScan laser_scan(const v1::LaserScan& scan, std::uint64_t ns) {
  foxglove::LaserScan out;
  set_time(out.mutable_timestamp(), ns);
  out.set_frame_id("map");
  const v1::Pose2D& p = scan.laser_pose();
  set_pose(out.mutable_pose(), p.x_m(), p.y_m(), 0, p.theta_rad());
  const int n = scan.ranges_m_size();
  out.set_start_angle(scan.angle_min_rad());
  out.set_end_angle(scan.angle_min_rad() + scan.angle_increment_rad() * std::max(0, n - 1));
  out.mutable_ranges()->Reserve(n);
  for (const float r : scan.ranges_m()) {
    const bool hit = std::isfinite(r) && r >= scan.range_min_m() && r <= scan.range_max_m();
    out.add_ranges(hit ? r : std::numeric_limits<double>::infinity());
  }
  return out;
}

}  // namespace conav::foxglove_ws
