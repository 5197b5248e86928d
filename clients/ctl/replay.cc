// conav-ctl replay FILE: a recording's summary, its figure and its time plots; no server.
#include <cmath>
#include <cstdio>
#include <iostream>

#include "clients/ctl/ctl.h"
#include "server/mcap/mcap_reader.h"
#include "server/mcap/replay.h"
#include "server/report/scene_svg.h"
#include "server/report/svg_canvas.h"
#include "server/report/time_plot_svg.h"

namespace conav::ctl {
namespace {

struct Options {
  std::string file, svg, plots_svg;
  bool json = false;
};

void print_spread(const char* name, const mcap::Spread& s, const char* unit) {
  if (s.n == 0) {
    std::printf("%-22s none\n", name);
    return;
  }
  std::printf("%-22s mean %.3g, p50 %.3g, p95 %.3g, p99 %.3g, max %.3g %s (n = %zu)\n", name,
              s.mean, s.p50, s.p95, s.p99, s.max, unit, s.n);
}

int run(const Ctl& ctl, const Options& o) {
  const mcap::Replay r = mcap::replay(mcap::read_mcap(o.file));
  const mcap::ReplaySummary& s = r.summary;
  if (!o.svg.empty()) report::write_file(o.svg, report::scene_svg(r.scene));
  if (!o.plots_svg.empty()) report::write_file(o.plots_svg, report::time_plots_svg(r.plots));
  if (ctl.json || o.json) {
    std::cout << s.to_json().dump(2) << std::endl;
    return 0;
  }
  std::printf("session %s%s\n", s.session_id.c_str(),
              s.complete ? "" : " (the recording was not closed: read to its last whole record)");
  std::printf("%-22s %.2f s\n", "duration", s.duration_s);
  if (s.time_to_goal_s) {
    std::printf("%-22s %.2f s\n", "time to goal", *s.time_to_goal_s);
  } else {
    std::printf("%-22s not reached\n", "time to goal");
  }
  if (std::isfinite(s.min_clearance_m)) {
    std::printf("%-22s %.3f m (robot centre to obstacle edge)\n", "min clearance",
                s.min_clearance_m);
  }
  std::printf("%-22s %zu\n", "new paths", s.new_paths);
  std::printf("%-22s %zu rejected, %zu QP infeasible, %zu force-limited\n", "replies", s.rejected,
              s.qp_infeasible, s.force_limited);
  print_spread("|F|", s.force_n, "N");
  print_spread("station round trip", s.round_trip_ms, "ms");
  print_spread("server compute", s.compute_us, "us");
  for (const auto& [topic, n] : s.messages) std::printf("  %-20s %zu messages\n", topic.c_str(), n);
  return 0;
}

}  // namespace

Command add_replay(CLI::App& app) {
  auto o = std::make_shared<Options>();
  CLI::App* c = app.add_subcommand("replay", "Summarise and draw a session's MCAP recording");
  c->add_option("file", o->file, "The recording (.mcap)")->required()->check(CLI::ExistingFile);
  c->add_option("--svg", o->svg, "Draw the session here (map, tree, path, track)");
  c->add_option("--plots-svg", o->plots_svg, "Draw force, speed, clearance and round trip here");
  c->add_flag("--json", o->json, "Print the summary as JSON (as conav-ctl --json replay)");
  return {c, [o](Ctl& ctl) { return run(ctl, *o); }};
}

}  // namespace conav::ctl
