#include "server/session/session_record.h"

#include <stdexcept>

#include <nlohmann/json.hpp>

#include "server/core/guidance/guidance_fields.h"
#include "server/core/planning/planner_fields.h"
#include "server/session/grid_id.h"

namespace conav::session {
namespace {

using nlohmann::json;

constexpr std::string_view kStateNames[] = {"planning", "ready", "failed", "at_goal"};

[[noreturn]] void malformed(const std::string& what) {
  throw std::invalid_argument("session record: " + what);
}

json pose_json(const geometry::Pose2& p) { return json::array({p.x, p.y, p.theta}); }

geometry::Pose2 pose_of(const json& j, const char* key) {
  const json& v = j.at(key);
  if (!v.is_array() || v.size() != 3) malformed(std::string(key) + " must be [x, y, theta]");
  return {v[0].get<double>(), v[1].get<double>(), v[2].get<double>()};
}

json map_json(const geometry::Map& m) {
  json obstacles = json::array();
  for (const geometry::Circle& c : m.obstacles) {
    obstacles.push_back({c.center.x(), c.center.y(), c.radius_m});
  }
  json out = {{"bounds", {m.bounds.x_min, m.bounds.y_min, m.bounds.x_max, m.bounds.y_max}},
              {"obstacles", obstacles}};
  if (m.grid) {
    const geometry::OccupancyGrid& g = m.grid->grid();
    out["grid"] = {{"id", grid_id(m.grid)},
                   {"width", g.width},
                   {"height", g.height},
                   {"resolution_m", g.resolution_m},
                   {"origin", pose_json(g.origin)},
                   {"unknown_free", g.unknown_free}};
  }
  return out;
}

geometry::Map map_of(const json& j, const GridSource& grids) {
  geometry::Map m;
  const json& b = j.at("bounds");
  if (!b.is_array() || b.size() != 4) malformed("map.bounds must be 4 numbers");
  m.bounds = {b[0].get<double>(), b[1].get<double>(), b[2].get<double>(), b[3].get<double>()};
  for (const json& c : j.at("obstacles")) {
    if (!c.is_array() || c.size() != 3) malformed("a map obstacle must be [x, y, r]");
    m.obstacles.push_back({{c[0].get<double>(), c[1].get<double>()}, c[2].get<double>()});
  }
  if (j.contains("grid")) {
    const json& g = j.at("grid");
    GridRef ref{g.at("id").get<std::string>(),
                g.at("width").get<std::uint32_t>(),
                g.at("height").get<std::uint32_t>(),
                g.at("resolution_m").get<double>(),
                pose_of(g, "origin"),
                g.at("unknown_free").get<bool>()};
    if (!grids) malformed("map.grid " + ref.id + ": no grids to read it from");
    try {
      m.grid = grids(ref);
    } catch (const std::invalid_argument& e) {
      malformed("map.grid " + ref.id + ": " + e.what());
    }
  }
  return m;
}

/// The parameters through their one list of names, so a new key is stored without a change
/// here; a key the record lacks keeps the default (a record from before the key existed).
template <class P, class Visit>
json params_json(const P& p, Visit visit) {
  json out = json::object();
  P copy = p;
  visit(copy, [&](const char* key, auto& field) { out[key] = field; });
  return out;
}

template <class P, class Visit>
void read_params(const json& j, P& p, Visit visit) {
  visit(p, [&](const char* key, auto& field) {
    if (const auto it = j.find(key); it != j.end()) {
      field = it->template get<std::remove_reference_t<decltype(field)>>();
    }
  });
}

template <class F>
auto parsed(std::string_view text, F&& read) {
  try {
    const json j = json::parse(text);
    if (!j.is_object()) malformed("not a JSON object");
    const int schema = j.at("schema").get<int>();
    if (schema < 1 || schema > kRecordSchema) {
      malformed("layout " + std::to_string(schema) + " is newer than this server's (" +
                std::to_string(kRecordSchema) + ")");
    }
    return read(j);
  } catch (const json::exception& e) {
    malformed(e.what());
  }
}

}  // namespace

std::string_view to_string(SessionState state) {
  return kStateNames[static_cast<std::size_t>(state)];
}

SessionState parse_session_state(std::string_view name) {
  for (std::size_t i = 0; i < std::size(kStateNames); ++i) {
    if (kStateNames[i] == name) return static_cast<SessionState>(i);
  }
  throw std::invalid_argument("unknown session state '" + std::string(name) + "'");
}

std::string to_json(const SessionRecord& r) {
  json obstacles = json::array();
  for (const auto& [id, c] : r.obstacles) {
    obstacles.push_back(
        {id, c.center.x(), c.center.y(), c.radius_m, c.velocity_mps.x(), c.velocity_mps.y()});
  }
  json guidance =
      params_json(r.guidance, [](auto& p, auto&& f) { guidance::visit_guidance_params(p, f); });
  guidance["mode"] = guidance::to_string(r.guidance.mode);
  guidance["cbf_model"] = guidance::to_string(r.guidance.cbf_model);
  const json j = {
      {"schema", kRecordSchema},
      {"id", r.id},
      {"token_hash", r.token_hash},
      {"watch_hash", r.watch_hash},
      {"owner", r.owner},
      {"map_id", r.map_id},
      {"map", map_json(r.map)},
      {"start", pose_json(r.start)},
      {"goal", pose_json(r.goal)},
      {"tree_start", pose_json(r.tree_start)},
      {"planner",
       params_json(r.planner, [](auto& p, auto&& f) { planning::visit_planner_params(p, f); })},
      {"guidance", guidance},
      {"state", to_string(r.state)},
      {"failure", r.failure},
      // kNoNode as -1: readable, and the same in every JSON reader.
      {"path_id", r.path_id == planning::kNoNode ? -1 : static_cast<std::int64_t>(r.path_id)},
      {"robot_pose", pose_json(r.robot_pose)},
      {"obstacles", obstacles},
      {"idle_since_unix_s", r.idle_since_unix_s},
      {"written_unix_s", r.written_unix_s},
      {"written_by", r.written_by},
      {"tree_nodes", r.tree_nodes},
      {"record", r.record},
  };
  return j.dump();
}

SessionRecord session_record_from_json(std::string_view text, const GridSource& grids) {
  return parsed(text, [&](const json& j) {
    SessionRecord r;
    r.id = j.at("id").get<std::string>();
    if (r.id.empty()) malformed("empty id");
    r.token_hash = j.at("token_hash").get<std::string>();
    r.watch_hash = j.at("watch_hash").get<std::string>();
    if (r.token_hash.size() != 64 || r.watch_hash.size() != 64) {
      malformed("token hashes must be 64 hex digits");
    }
    r.owner = j.at("owner").get<std::string>();
    r.map_id = j.at("map_id").get<std::string>();
    r.map = map_of(j.at("map"), grids);
    r.start = pose_of(j, "start");
    r.goal = pose_of(j, "goal");
    r.tree_start = pose_of(j, "tree_start");
    read_params(j.at("planner"), r.planner,
                [](auto& p, auto&& f) { planning::visit_planner_params(p, f); });
    const json& g = j.at("guidance");
    read_params(g, r.guidance, [](auto& p, auto&& f) { guidance::visit_guidance_params(p, f); });
    try {
      r.guidance.mode = guidance::parse_guidance_mode(g.at("mode").get<std::string>());
      r.guidance.cbf_model = guidance::parse_cbf_model(g.at("cbf_model").get<std::string>());
      r.state = parse_session_state(j.at("state").get<std::string>());
    } catch (const std::invalid_argument& e) {
      malformed(e.what());
    }
    r.failure = j.at("failure").get<std::string>();
    r.record = j.value("record", false);  // Not in records written before recordings came.
    const std::int64_t path = j.at("path_id").get<std::int64_t>();
    if (path < -1 || path >= static_cast<std::int64_t>(planning::kNoNode)) {
      malformed("path_id out of range");
    }
    r.path_id = path < 0 ? planning::kNoNode : static_cast<planning::NodeId>(path);
    r.robot_pose = pose_of(j, "robot_pose");
    for (const json& o : j.at("obstacles")) {
      if (!o.is_array() || o.size() != 6) malformed("an obstacle must be [id, x, y, r, vx, vy]");
      guidance::MovingCircle c;
      c.center = {o[1].get<double>(), o[2].get<double>()};
      c.radius_m = o[3].get<double>();
      c.velocity_mps = {o[4].get<double>(), o[5].get<double>()};
      r.obstacles.emplace_back(o[0].get<std::uint32_t>(), c);
    }
    r.idle_since_unix_s = j.at("idle_since_unix_s").get<double>();
    r.written_unix_s = j.at("written_unix_s").get<double>();
    r.written_by = j.value("written_by", std::string());
    r.tree_nodes = j.value("tree_nodes", std::size_t{0});
    return r;
  });
}

std::string to_json(const MapRecord& r) {
  return json{{"schema", kRecordSchema},
              {"id", r.id},
              {"name", r.name},
              {"owner", r.owner},
              {"map", map_json(r.map)}}
      .dump();
}

MapRecord map_record_from_json(std::string_view text, const GridSource& grids) {
  return parsed(text, [&](const json& j) {
    MapRecord r;
    r.id = j.at("id").get<std::string>();
    if (r.id.empty()) malformed("empty map id");
    r.name = j.at("name").get<std::string>();
    r.owner = j.at("owner").get<std::string>();
    r.map = map_of(j.at("map"), grids);
    return r;
  });
}

}  // namespace conav::session
