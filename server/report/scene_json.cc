#include "server/report/scene_json.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "server/core/geometry/distance_field.h"
#include "server/report/grid_image.h"
#include "server/report/svg_canvas.h"

namespace conav::report {
namespace {

using nlohmann::json;

json xy(const Eigen::Vector2d& p) { return json::array({p.x(), p.y()}); }

json points(const std::vector<geometry::Pose2>& poses) {
  json out = json::array();
  for (const geometry::Pose2& p : poses) out.push_back(json::array({p.x, p.y}));
  return out;
}

json item(const char* shape, const char* id, const char* cls, json attrs) {
  json i = {{"shape", shape}, {"attrs", std::move(attrs)}};
  if (id[0] != '\0') i["id"] = id;
  if (cls[0] != '\0') i["class"] = cls;
  return i;
}

json circle(const Eigen::Vector2d& c, double r, const char* id, const char* cls, json attrs) {
  json i = item("circle", id, cls, std::move(attrs));
  i["c"] = xy(c);
  i["r"] = r;
  return i;
}

json polyline(const std::vector<geometry::Pose2>& poses, const char* id, json attrs) {
  json i = item("polyline", id, "", std::move(attrs));
  i["points"] = points(poses);
  return i;
}

json layer(const char* id, json items) { return {{"id", id}, {"items", std::move(items)}}; }

/// A vector drawn from `from`, `scale` metres per unit.
json arrow(const Eigen::Vector2d& from, const Eigen::Vector2d& v, double scale, const char* id,
           const char* colour) {
  json i = item("line", id, "vector", {{"stroke", colour}, {"stroke-width", 2.5}});
  i["a"] = xy(from);
  i["b"] = xy(from + scale * v);
  return i;
}

}  // namespace

json path_layer(const std::vector<geometry::Pose2>& path) {
  json items = json::array();
  if (!path.empty()) {
    items.push_back(polyline(
        path, "path", {{"stroke", "black"}, {"stroke-width", 2.5}, {"stroke-dasharray", "8,5"}}));
  }
  return layer("path", std::move(items));
}

json trail_layer(const std::vector<geometry::Pose2>& track) {
  json items = json::array();
  if (!track.empty()) {
    items.push_back(polyline(track, "trail", {{"stroke", "#2ca02c"}, {"stroke-width", 2.5}}));
  }
  return layer("trail", std::move(items));
}

json scene_drawing(const Scene& s) {
  const geometry::Bounds& b = s.map.bounds;
  json map = json::array();
  if (s.map.grid) {
    // The grid under everything: one image, placed by its frame's corner and turn.
    const geometry::OccupancyGrid& g = s.map.grid->grid();
    json image = item("image", "grid", "grid", json::object());
    image["corner"] = json::array({g.origin.x, g.origin.y});
    image["size"] = json::array({g.width * g.resolution_m, g.height * g.resolution_m});
    image["yaw"] = g.origin.theta;
    image["href"] = grid_png_data_uri(g);
    map.push_back(std::move(image));
  }
  json bounds =
      item("rect", "bounds", "", {{"fill", "none"}, {"stroke", "black"}, {"stroke-width", 1.5}});
  bounds["b"] = json::array({b.x_min, b.y_min, b.x_max, b.y_max});
  map.push_back(std::move(bounds));
  for (const geometry::Circle& c : s.map.obstacles) {
    map.push_back(circle(c.center, c.radius_m, "", "obstacle", {{"fill", "#9a9a9a"}}));
    if (s.ring_m > 0.0 || s.d_safe_m2 > 0.0) {
      const double ring = s.d_safe_m2 > 0.0 ? std::sqrt(c.radius_m * c.radius_m + s.d_safe_m2)
                                            : c.radius_m + s.ring_m;
      map.push_back(circle(c.center, ring, "", "obstacle-ring",
                           {{"fill", "none"}, {"stroke", "#d62728"}, {"stroke-width", 1}}));
    }
  }
  json tree = json::array();
  if (!s.tree_edges.empty()) {
    json t = item("paths", "tree", "tree",
                  {{"stroke", "#1f77b4"}, {"stroke-width", 0.5}, {"stroke-opacity", 0.7}});
    t["paths"] = json::array();
    for (const auto& edge : s.tree_edges) t["paths"].push_back(points(edge));
    tree.push_back(std::move(t));
  }
  json marks = json::array();
  if (s.start) {
    json d = item("dot", "start", "", {{"fill", "#1f3fb4"}});
    d["c"] = xy(*s.start);
    d["r_px"] = 6.0;
    marks.push_back(std::move(d));
  }
  if (s.goal) {
    json x = item("cross", "goal", "", {{"stroke", "#d62728"}, {"stroke-width", 3}});
    x["c"] = xy(*s.goal);
    x["size_px"] = 8.0;
    marks.push_back(std::move(x));
  }
  return {{"bounds", json::array({b.x_min, b.y_min, b.x_max, b.y_max})},
          {"px_per_m", 700.0 / std::max(b.width_m(), b.height_m())},
          {"margin_px", 20.0},
          {"layers", json::array({layer("map", std::move(map)), layer("tree", std::move(tree)),
                                  path_layer(s.path), trail_layer(s.track),
                                  layer("marks", std::move(marks))})}};
}

json live_layer(const LiveView& v) {
  json items = json::array();
  for (const geometry::Circle& c : v.dynamic) {
    items.push_back(circle(c.center, c.radius_m, "", "dynamic-obstacle",
                           {{"fill", "#ff7f0e"}, {"fill-opacity", 0.8}}));
  }
  for (const geometry::Circle& c : v.sensed) {
    items.push_back(circle(c.center, c.radius_m, "", "sensed-obstacle",
                           {{"fill", "#8c564b"}, {"fill-opacity", 0.6}}));
  }
  if (v.temp_goal) {
    json d = item("dot", "temp-goal", "", {{"fill", "#9467bd"}});
    d["c"] = xy(*v.temp_goal);
    d["r_px"] = 4.0;
    items.push_back(std::move(d));
  }
  const Eigen::Vector2d p = v.robot.position();
  json robot = circle(
      p, kRobotDrawRadiusM, "robot", "robot",
      {{"fill", "#2ca02c"}, {"fill-opacity", 0.5}, {"stroke", "#185c18"}, {"stroke-width", 1.5}});
  robot["data"] = {{"x", v.robot.x}, {"y", v.robot.y}, {"theta", v.robot.theta}};
  items.push_back(std::move(robot));
  json heading =
      item("line", "robot-heading", "robot", {{"stroke", "#185c18"}, {"stroke-width", 2}});
  heading["a"] = xy(p);
  heading["b"] = xy(p + kRobotDrawRadiusM * v.robot.heading());
  items.push_back(std::move(heading));
  items.push_back(arrow(p, v.u_ref_mps, kVelocityDrawS, "vector-u-ref", "#7f7f7f"));
  items.push_back(arrow(p, v.u_clf_mps, kVelocityDrawS, "vector-u-clf", "#1f77b4"));
  items.push_back(arrow(p, v.u_cbf_mps, kVelocityDrawS, "vector-u-cbf", "#2ca02c"));
  items.push_back(arrow(p, v.force_n, kForceDrawMPerN, "vector-force", "#d62728"));
  return layer("live", std::move(items));
}

namespace {

Eigen::Vector2d to_xy(const json& a) { return {a.at(0).get<double>(), a.at(1).get<double>()}; }

std::vector<geometry::Pose2> to_poses(const json& pts) {
  std::vector<geometry::Pose2> out;
  out.reserve(pts.size());
  for (const json& p : pts) out.push_back({p.at(0).get<double>(), p.at(1).get<double>(), 0.0});
  return out;
}

std::string escaped(const std::string& v) {
  std::string out;
  for (const char c : v) {
    if (c == '"') {
      out += "&quot;";
    } else if (c == '&') {
      out += "&amp;";
    } else if (c == '<') {
      out += "&lt;";
    } else {
      out += c;
    }
  }
  return out;
}

std::string value_text(const json& v) {
  if (v.is_string()) return v.get<std::string>();
  if (v.is_number()) return v.dump();
  return v.dump();
}

/// id, class, data-* and the SVG attributes of an item, as one attribute string.
std::string attributes(const json& i) {
  std::string out;
  if (i.contains("id")) out += "id=\"" + escaped(i["id"].get<std::string>()) + "\" ";
  if (i.contains("class")) out += "class=\"" + escaped(i["class"].get<std::string>()) + "\" ";
  if (i.contains("data")) {
    for (const auto& [k, v] : i["data"].items()) {
      out += "data-" + k;
      out += "=\"" + escaped(value_text(v)) + "\" ";
    }
  }
  const json attrs = i.value("attrs", json::object());  // A copy: items() must not dangle.
  for (const auto& [k, v] : attrs.items()) {
    out += k;
    out += "=\"" + escaped(value_text(v)) + "\" ";
  }
  return out;
}

}  // namespace

std::string render_svg(const json& d) {
  const json& b = d.at("bounds");
  const geometry::Bounds bounds{b.at(0).get<double>(), b.at(1).get<double>(), b.at(2).get<double>(),
                                b.at(3).get<double>()};
  SvgCanvas svg(bounds, d.at("px_per_m").get<double>(), d.at("margin_px").get<double>());
  for (const json& l : d.at("layers")) {
    for (const json& i : l.at("items")) {
      const std::string shape = i.at("shape").get<std::string>();
      const std::string a = attributes(i);
      if (shape == "rect") {
        const json& r = i.at("b");
        svg.rect({r.at(0).get<double>(), r.at(1).get<double>(), r.at(2).get<double>(),
                  r.at(3).get<double>()},
                 a);
      } else if (shape == "circle") {
        svg.circle(to_xy(i.at("c")), i.at("r").get<double>(), a);
      } else if (shape == "dot") {
        svg.dot_px(to_xy(i.at("c")), i.at("r_px").get<double>(), a);
      } else if (shape == "polyline") {
        svg.polyline(to_poses(i.at("points")), a);
      } else if (shape == "paths") {
        std::vector<std::vector<geometry::Pose2>> paths;
        for (const json& p : i.at("paths")) paths.push_back(to_poses(p));
        svg.paths(paths, a);
      } else if (shape == "line") {
        svg.line(to_xy(i.at("a")), to_xy(i.at("b")), a);
      } else if (shape == "cross") {
        svg.cross_px(to_xy(i.at("c")), i.at("size_px").get<double>(), a);
      } else if (shape == "image") {
        const json& size = i.at("size");
        svg.image(to_xy(i.at("corner")), size.at(0).get<double>(), size.at(1).get<double>(),
                  i.at("yaw").get<double>(), i.at("href").get<std::string>(), a);
      } else {
        throw std::invalid_argument("drawing: unknown shape '" + shape + "'");
      }
    }
  }
  return svg.str();
}

}  // namespace conav::report
