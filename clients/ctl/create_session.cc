#include <cstdio>
#include <iostream>

#include "clients/ctl/ctl.h"
#include "proto/convert/geometry_wire.h"
#include "server/config/map_yaml.h"
#include "server/config/pose_text.h"
#include "server/core/geometry/scenario.h"

namespace conav::ctl {
namespace {

struct Options {
  std::string scenario = "default", map_file, map_id, start, goal;
  std::uint32_t seed = 0, nodes = 0;
  bool forward_turn = false;
  std::string cbf_model;  ///< Empty: the server's.
  bool shield = false;
  bool record = false;
  double d_max_m = 0.0;
};

/// Uploads the map file; returns its id, and the file's start and goal where it has them.
std::string upload(Ctl& ctl, const Options& o, geometry::Pose2& start, geometry::Pose2& goal) {
  const config::MapDocument doc = config::load_map_file(o.map_file);
  if (!doc.start && o.start.empty()) throw Failure(o.map_file + " has no start: pass --start");
  if (!doc.goal && o.goal.empty()) throw Failure(o.map_file + " has no goal: pass --goal");
  const std::string id = upload_map_file(ctl, doc).map_id();
  if (doc.start) start = *doc.start;
  if (doc.goal) goal = *doc.goal;
  return id;
}

int run(Ctl& ctl, const Options& o) {
  v1::CreateSessionRequest req;
  geometry::Pose2 start, goal;
  if (!o.map_file.empty()) {
    req.set_map_id(upload(ctl, o, start, goal));
  } else if (!o.map_id.empty()) {
    if (o.start.empty() || o.goal.empty()) throw Failure("--map-id needs --start and --goal");
    req.set_map_id(o.map_id);
  } else {
    const geometry::Scenario sc = geometry::builtin_scenario(o.scenario);
    req.set_map_id(o.scenario);
    start = sc.start;
    goal = sc.goal;
  }
  if (!o.start.empty()) start = config::parse_pose_text(o.start);
  if (!o.goal.empty()) goal = config::parse_pose_text(o.goal);
  *req.mutable_start() = convert::to_proto(start);
  *req.mutable_goal() = convert::to_proto(goal);
  if (o.seed != 0) req.mutable_planner()->set_seed(o.seed);
  if (o.nodes != 0) req.mutable_planner()->set_max_nodes(o.nodes);
  req.set_record(o.record);
  if (o.d_max_m > 0.0) req.mutable_guidance()->set_d_max_m(o.d_max_m);
  if (o.forward_turn) req.mutable_guidance()->set_turn_toward_safe_velocity(true);
  if (o.cbf_model == "point") req.mutable_guidance()->set_cbf_model(v1::CBF_MODEL_POINT);
  if (o.cbf_model == "lookahead") req.mutable_guidance()->set_cbf_model(v1::CBF_MODEL_LOOKAHEAD);
  if (o.shield) req.mutable_guidance()->set_shield(true);
  grpc::ClientContext ctx;
  ctl.server_call(ctx);
  v1::CreateSessionResponse resp;
  check(ctl.stub->CreateSession(&ctx, req, &resp));
  if (ctl.json) {
    std::cout << to_json(resp) << '\n';
  } else {
    std::printf("session %s\ntoken   %s\nwatch   %s\n", resp.session_id().c_str(),
                resp.token().c_str(), resp.watch_token().c_str());
  }
  return 0;
}

}  // namespace

Command add_create_session(CLI::App& app) {
  auto o = std::make_shared<Options>();
  CLI::App* c = app.add_subcommand("create-session", "Create a session (planning starts)");
  c->add_option("--scenario", o->scenario, "Built-in map: default, trap")->capture_default_str();
  c->add_option("--map", o->map_file, "Upload this map file (YAML) and use it")
      ->check(CLI::ExistingFile);
  c->add_option("--map-id", o->map_id,
                "Use this map on the server (an id `maps` lists; with --start and --goal)");
  c->add_option("--start", o->start, "Start pose x,y,theta; default: the scenario's");
  c->add_option("--goal", o->goal, "Goal pose x,y,theta; default: the scenario's");
  c->add_option("--seed", o->seed, "Planner seed");
  c->add_option("--nodes", o->nodes, "Tree size");
  c->add_flag("--turn-toward-safe-velocity", o->forward_turn,
              "Haptic turn cue toward u_cbf (for forward-only stations)");
  c->add_option("--cbf-model", o->cbf_model,
                "point (the seed's) or lookahead (a unicycle's look-ahead point); default: the "
                "server's")
      ->check(CLI::IsMember({"point", "lookahead"}));
  c->add_option("--d-max", o->d_max_m,
                "Algorithm 3's d_max (m): how far off its path the robot may go before "
                "another path is offered (default: the server's)");
  c->add_flag("--record", o->record,
              "Record it to an MCAP file (when the server records: its recording.dir)");
  c->add_flag("--shield", o->shield,
              "The safety shield: the pilot's commands pass the CBF before they drive the robot");
  return {c, [o](Ctl& ctl) { return run(ctl, *o); }};
}

}  // namespace conav::ctl
