// conav-ctl: create, inspect, watch and close sessions on a conav-server.
#include <cstdio>
#include <iostream>

#include <google/protobuf/util/json_util.h>
#include <CLI/CLI.hpp>

#include "clients/common/command_line.h"

#include "clients/common/connection.h"
#include "grpc/health/v1/health.grpc.pb.h"
#include "server/config/map_yaml.h"
#include "server/config/pose_text.h"
#include "server/core/geometry/scenario.h"
#include "server/report/svg_canvas.h"

namespace {

using conav::clients::describe;
namespace v1 = conav::v1;

struct Failure : std::runtime_error {
  using std::runtime_error::runtime_error;
};

void check(const grpc::Status& s) {
  if (!s.ok()) throw Failure(describe(s));
}

std::string to_json(const google::protobuf::Message& m) {
  std::string out;
  google::protobuf::util::JsonPrintOptions o;
  o.preserve_proto_field_names = true;
  o.always_print_primitive_fields = true;
  (void)google::protobuf::util::MessageToJsonString(m, &out, o);
  return out;
}

const char* state_name(v1::SessionState s) {
  switch (s) {
    case v1::SESSION_STATE_PLANNING:
      return "planning";
    case v1::SESSION_STATE_READY:
      return "ready";
    case v1::SESSION_STATE_FAILED:
      return "failed";
    case v1::SESSION_STATE_AT_GOAL:
      return "at goal";
    default:
      return "?";
  }
}

void print_info(const v1::SessionInfo& i) {
  std::printf("%-14s %-8s %-9s nodes %6u  path %5u  robot (%.2f, %.2f)%s%s%s\n",
              i.session_id().c_str(), i.map_id().c_str(), state_name(i.state()), i.tree_nodes(),
              i.path_id(), i.robot_pose().x_m(), i.robot_pose().y_m(),
              i.shared_tree() ? "  shared tree" : "", i.pilot_connected() ? "  pilot" : "",
              i.robot_connected() ? "  robot" : "");
  if (!i.failure().empty()) std::printf("  failure: %s\n", i.failure().c_str());
}

v1::Pose2D pose(const conav::geometry::Pose2& p) {
  v1::Pose2D out;
  out.set_x_m(p.x);
  out.set_y_m(p.y);
  out.set_theta_rad(p.theta);
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"conav-ctl: sessions and maps on a conav-server"};
  std::string server = "127.0.0.1:50051";
  bool json = false;
  app.add_option("--server", server, "conav-server address host:port")->capture_default_str();
  app.add_flag("--json", json, "Print JSON");
  app.require_subcommand(1);

  std::string scenario = "default", map_file, start, goal;
  std::uint32_t seed = 0, nodes = 0;
  auto* create = app.add_subcommand("create-session", "Create a session (planning starts)");
  create->add_option("--scenario", scenario, "Built-in map: default, trap")->capture_default_str();
  create->add_option("--map", map_file, "Upload this map file (YAML) and use it")
      ->check(CLI::ExistingFile);
  create->add_option("--start", start, "Start pose x,y,theta; default: the scenario's");
  create->add_option("--goal", goal, "Goal pose x,y,theta; default: the scenario's");
  create->add_option("--seed", seed, "Planner seed");
  create->add_option("--nodes", nodes, "Tree size");
  bool forward_turn = false;
  create->add_flag("--turn-toward-safe-velocity", forward_turn,
                   "Haptic turn cue toward u_cbf (for forward-only stations)");
  std::string id, token;
  std::size_t count = 0;
  app.add_subcommand("list", "List sessions");
  auto* get = app.add_subcommand("get", "Show one session");
  get->add_option("id", id, "Session id")->required();
  auto* close = app.add_subcommand("close", "Close a session");
  close->add_option("id", id, "Session id")->required();
  close->add_option("--token", token, "The session's token")->required();
  auto* watch = app.add_subcommand("watch", "Stream a session's snapshots (Ctrl-C to stop)");
  watch->add_option("id", id, "Session id")->required();
  watch->add_option("--count", count, "Stop after this many snapshots (0: never)");
  bool until_goal = false;
  std::string watch_svg;
  watch->add_flag("--until-goal", until_goal, "Stop once the session is at its goal");
  watch->add_option("--svg", watch_svg, "At the end, draw the map, path and robot's track here");
  app.add_subcommand("health", "Ask the server's grpc.health.v1 service");
  app.add_subcommand("maps", "List maps");

  if (const auto code = conav::clients::parse_command_line(app, argc, argv, "conav-ctl")) {
    return *code;
  }

  try {
    auto channel = conav::clients::connect(server);
    auto stub = v1::CoNav::NewStub(channel);
    const std::string sub = app.get_subcommands().front()->get_name();
    if (sub == "health") {
      auto health = grpc::health::v1::Health::NewStub(channel);
      grpc::ClientContext ctx;
      grpc::health::v1::HealthCheckResponse resp;
      check(health->Check(&ctx, {}, &resp));
      const bool serving = resp.status() == grpc::health::v1::HealthCheckResponse::SERVING;
      if (json) {
        std::printf("{\"status\": \"%s\"}\n", serving ? "SERVING" : "NOT_SERVING");
      } else {
        std::printf("%s\n", serving ? "SERVING" : "NOT_SERVING");
      }
      return serving ? 0 : 1;
    }
    if (sub == "create-session") {
      v1::CreateSessionRequest req;
      conav::geometry::Pose2 s, g;
      if (!map_file.empty()) {
        const conav::config::MapDocument doc = conav::config::load_map_file(map_file);
        v1::UploadMapRequest up;
        v1::Map* m = up.mutable_map();
        m->set_name(doc.name);
        m->set_x_min_m(doc.map.bounds.x_min);
        m->set_y_min_m(doc.map.bounds.y_min);
        m->set_x_max_m(doc.map.bounds.x_max);
        m->set_y_max_m(doc.map.bounds.y_max);
        for (const auto& c : doc.map.obstacles) {
          v1::Circle* o = m->add_obstacles();
          o->set_x_m(c.center.x());
          o->set_y_m(c.center.y());
          o->set_radius_m(c.radius_m);
        }
        grpc::ClientContext ctx;
        v1::MapInfo info;
        check(stub->UploadMap(&ctx, up, &info));
        req.set_map_id(info.map_id());
        if (doc.start) s = *doc.start;
        if (doc.goal) g = *doc.goal;
        if (!doc.start && start.empty()) throw Failure(map_file + " has no start: pass --start");
        if (!doc.goal && goal.empty()) throw Failure(map_file + " has no goal: pass --goal");
      } else {
        const conav::geometry::Scenario sc = conav::geometry::builtin_scenario(scenario);
        req.set_map_id(scenario);
        s = sc.start;
        g = sc.goal;
      }
      if (!start.empty()) s = conav::config::parse_pose_text(start);
      if (!goal.empty()) g = conav::config::parse_pose_text(goal);
      *req.mutable_start() = pose(s);
      *req.mutable_goal() = pose(g);
      if (seed != 0) req.mutable_planner()->set_seed(seed);
      if (nodes != 0) req.mutable_planner()->set_max_nodes(nodes);
      if (forward_turn) req.mutable_guidance()->set_turn_toward_safe_velocity(true);
      grpc::ClientContext ctx;
      v1::CreateSessionResponse resp;
      check(stub->CreateSession(&ctx, req, &resp));
      if (json) {
        std::cout << to_json(resp) << '\n';
      } else {
        std::printf("session %s\ntoken   %s\n", resp.session_id().c_str(), resp.token().c_str());
      }
      return 0;
    }
    if (sub == "list") {
      grpc::ClientContext ctx;
      v1::ListSessionsResponse resp;
      check(stub->ListSessions(&ctx, {}, &resp));
      if (json) {
        std::cout << to_json(resp) << '\n';
      } else {
        for (const auto& i : resp.sessions()) print_info(i);
        if (resp.sessions().empty()) std::printf("no sessions\n");
      }
      return 0;
    }
    if (sub == "maps") {
      grpc::ClientContext ctx;
      v1::ListMapsResponse resp;
      check(stub->ListMaps(&ctx, {}, &resp));
      if (json) {
        std::cout << to_json(resp) << '\n';
      } else {
        for (const auto& m : resp.maps()) {
          std::printf("%-10s %-12s %d obstacles\n", m.map_id().c_str(), m.map().name().c_str(),
                      m.map().obstacles_size());
        }
      }
      return 0;
    }
    if (sub == "get") {
      grpc::ClientContext ctx;
      v1::GetSessionRequest req;
      req.set_session_id(id);
      v1::SessionInfo info;
      check(stub->GetSession(&ctx, req, &info));
      if (json) {
        std::cout << to_json(info) << '\n';
      } else {
        print_info(info);
      }
      return 0;
    }
    if (sub == "close") {
      grpc::ClientContext ctx;
      conav::clients::authorize(ctx, id, token);
      v1::CloseSessionResponse resp;
      check(stub->CloseSession(&ctx, {}, &resp));
      if (json) {
        std::printf("{\"closed\": \"%s\"}\n", id.c_str());
      } else {
        std::printf("closed %s\n", id.c_str());
      }
      return 0;
    }
    if (sub == "watch") {
      grpc::ClientContext ctx;
      v1::WatchRequest req;
      req.set_session_id(id);
      auto reader = stub->Watch(&ctx, req);
      v1::SessionSnapshot snap;
      std::size_t seen = 0;
      std::vector<conav::geometry::Pose2> track, path;
      std::string map_id;
      bool done = false;
      while (!done && (count == 0 || seen < count) && reader->Read(&snap)) {
        ++seen;
        const auto& rp = snap.info().robot_pose();
        track.push_back({rp.x_m(), rp.y_m(), rp.theta_rad()});
        map_id = snap.info().map_id();
        if (snap.path_size() > 0) {
          path.clear();
          for (const auto& p : snap.path()) path.push_back({p.x_m(), p.y_m(), p.theta_rad()});
        }
        done = until_goal && snap.info().state() == v1::SESSION_STATE_AT_GOAL;
        if (json) {
          std::cout << to_json(snap) << std::endl;
        } else {
          std::printf("%s  |F| %.2f N  u_ref (%.2f, %.2f)", state_name(snap.info().state()),
                      std::hypot(snap.force_n().x(), snap.force_n().y()), snap.u_ref_mps().x(),
                      snap.u_ref_mps().y());
          for (const auto& e : snap.events()) std::printf("  [%s]", e.c_str());
          std::printf("\n");
          std::fflush(stdout);
        }
      }
      if ((count != 0 && seen >= count) || done) ctx.TryCancel();
      const grpc::Status s = reader->Finish();
      if (!s.ok() && s.error_code() != grpc::StatusCode::CANCELLED) check(s);
      if (!watch_svg.empty()) {
        grpc::ClientContext maps_ctx;
        v1::ListMapsResponse maps;
        check(stub->ListMaps(&maps_ctx, {}, &maps));
        for (const auto& m : maps.maps()) {
          if (m.map_id() != map_id) continue;
          const conav::geometry::Bounds b{m.map().x_min_m(), m.map().y_min_m(), m.map().x_max_m(),
                                          m.map().y_max_m()};
          conav::report::SvgCanvas svg(b, 700.0 / std::max(b.width_m(), b.height_m()));
          svg.rect(b, R"(fill="none" stroke="black" stroke-width="1.5")");
          for (const auto& o : m.map().obstacles()) {
            svg.circle({o.x_m(), o.y_m()}, o.radius_m(), R"(fill="#9a9a9a")");
          }
          svg.polyline(path, R"(stroke="black" stroke-width="2.5" stroke-dasharray="9,5")");
          svg.polyline(track, R"(stroke="#2ca02c" stroke-width="2.5")");
          if (!track.empty()) svg.dot(track.front().position(), 6.0, "#1f3fb4");
          if (!path.empty()) svg.cross(path.back().position(), 8.0, "#d62728");
          conav::report::write_file(watch_svg, svg.str());
        }
      }
      return 0;
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "conav-ctl: error: %s\n", e.what());
    return 2;
  }
  return 2;
}
