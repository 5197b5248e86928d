#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <thread>

#include "clients/common/map_transfer.h"
#include "clients/ctl/ctl.h"
#include "proto/convert/geometry_wire.h"
#include "server/report/scene_svg.h"
#include "server/report/svg_canvas.h"

namespace conav::ctl {
namespace {

struct Options {
  std::string id, token, svg;
  std::size_t count = 0;
  bool until_goal = false;
};

/// The session's map, path and the robot's track as a figure.
void draw(Ctl& ctl, const Options& o, const std::string& map_id, const report::Scene& seen) {
  grpc::ClientContext ctx;
  ctl.session_call(ctx, o.id, o.token);
  report::Scene scene = seen;
  try {
    scene.map = clients::download_map(*ctl.stub, ctx, map_id);  // A grid's cells too.
  } catch (const std::runtime_error& e) {
    throw Failure(e.what());
  }
  report::write_file(o.svg, report::scene_svg(scene));
}

int run(Ctl& ctl, const Options& o) {
  std::size_t seen = 0;
  report::Scene scene;
  std::string map_id;
  bool done = false;
  // A server that restarts (on its store) or fails over ends the stream UNAVAILABLE: watch on
  // from the same session, as the robot and the station do, for up to 10 s of refusals.
  for (int refused = 0; !done && refused < 50;) {
    grpc::ClientContext ctx;
    ctl.session_call(ctx, o.id, o.token);
    v1::WatchRequest req;
    req.set_session_id(o.id);
    auto reader = ctl.stub->Watch(&ctx, req);
    v1::SessionSnapshot snap;
    while (!done && (o.count == 0 || seen < o.count) && reader->Read(&snap)) {
      ++seen;
      refused = 0;
      scene.track.push_back(convert::from_proto(snap.info().robot_pose()));
      map_id = snap.info().map_id();
      if (snap.path_size() > 0) {
        scene.path.clear();
        for (const auto& p : snap.path()) scene.path.push_back(convert::from_proto(p));
      }
      done = o.until_goal && snap.info().state() == v1::SESSION_STATE_AT_GOAL;
      if (ctl.json) {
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
    const bool enough = (o.count != 0 && seen >= o.count) || done;
    if (enough) ctx.TryCancel();
    const grpc::Status s = reader->Finish();
    if (enough) break;
    if (s.error_code() != grpc::StatusCode::UNAVAILABLE) {
      if (!s.ok() && s.error_code() != grpc::StatusCode::CANCELLED) check(s);
      break;
    }
    ++refused;
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  if (!o.svg.empty()) {
    if (!scene.track.empty()) scene.start = scene.track.front().position();
    if (!scene.path.empty()) scene.goal = scene.path.back().position();
    draw(ctl, o, map_id, scene);
  }
  return 0;
}

}  // namespace

Command add_watch(CLI::App& app) {
  auto o = std::make_shared<Options>();
  CLI::App* w = app.add_subcommand("watch", "Stream a session's snapshots (Ctrl-C to stop)");
  w->add_option("id", o->id, "Session id")->required();
  w->add_option("--token", o->token, "Its token or watch token (default: the API key)");
  w->add_option("--count", o->count, "Stop after this many snapshots (0: never)");
  w->add_flag("--until-goal", o->until_goal, "Stop once the session is at its goal");
  w->add_option("--svg", o->svg, "At the end, draw the map, path and robot's track here");
  return {w, [o](Ctl& ctl) { return run(ctl, *o); }};
}

}  // namespace conav::ctl
