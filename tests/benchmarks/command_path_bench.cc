// What one pilot command costs the server, piece by piece, in the order PilotReactor runs
// them (docs/threading.md, "What a command costs"). Run:
//   build/bin/conav_command_path_bench --benchmark_repetitions=5
//     --benchmark_enable_random_interleaving=true --benchmark_report_aggregates_only=true
// The whole (gRPC included) is tests/benchmarks/capacity.sh's CPU per command; gRPC's part is
// that less these.
#include <benchmark/benchmark.h>

#include "conav/v1/conav.pb.h"
#include "server/convert/stream_wire.h"
#include "server/core/guidance/guidance.h"
#include "server/core/planning/plan_tree.h"
#include "server/session/session.h"

namespace conav::session {
namespace {

v1::PilotCommand a_command() {
  v1::PilotCommand c;
  c.set_seq(12345);
  c.set_stamp_s(1.7e9);
  c.set_speed_mps(0.4);
  c.set_yaw_rate_radps(0.2);
  return c;
}

/// A ready session on the default map (2,000-node tree, the server's default), its robot
/// streaming, as the server holds one.
struct Ready {
  ManualClock clock;
  geometry::Scenario scenario = geometry::builtin_scenario("default");
  Session::Settings settings;
  std::unique_ptr<Session> session;
  std::shared_ptr<const planning::PlannedTree> tree;

  Ready() {
    planning::silence_planner_info_logs();
    settings.planner.max_nodes = 2000;
    session = std::make_unique<Session>("s1-abcd", "token", "watch", "open", "default", scenario,
                                        settings, clock);
    auto outcome = std::make_shared<TreeOutcome>();
    const planning::PlanResult r = planning::plan_tree(scenario, settings.planner);
    tree = r.tree;
    outcome->tree = r.tree;
    outcome->solved = r.status == planning::PlanStatus::kSolved;
    session->on_tree(outcome, false);
    (void)session->drive({scenario.start, 0.3, 0.0, 0});
  }
};

Ready& ready() {
  static Ready r;
  return r;
}

void BM_WireCheck(benchmark::State& state) {
  const v1::PilotCommand c = a_command();
  for (auto _ : state) {
    const convert::WireProblem p = convert::pilot_command_problem(c);
    benchmark::DoNotOptimize(p);
    const PilotInput in = convert::from_proto(c);
    benchmark::DoNotOptimize(in);
  }
}
BENCHMARK(BM_WireCheck);

/// Session::guide: the session's lock, the delay filter, the guidance step, the set-point.
void BM_SessionGuide(benchmark::State& state) {
  Ready& r = ready();
  const PilotInput in = convert::from_proto(a_command());
  for (auto _ : state) {
    const PilotResult res = r.session->guide(in);
    benchmark::DoNotOptimize(res);
  }
}
BENCHMARK(BM_SessionGuide);

/// The guidance step alone, at the same pose with the same map: the rest of BM_SessionGuide
/// is the session's own.
void BM_GuidanceStepOfTheSession(benchmark::State& state) {
  Ready& r = ready();
  guidance::Guidance g(r.settings.guidance, r.tree, r.scenario.goal);
  std::vector<guidance::MovingCircle> obstacles;
  for (const auto& c : r.scenario.map.obstacles)
    obstacles.push_back({c.center, c.radius_m, Eigen::Vector2d::Zero()});
  const geometry::Pose2 p = r.scenario.start;
  const Eigen::Vector2d u_ref = 0.4 * p.heading();
  for (auto _ : state) {
    const guidance::GuidanceOutput out =
        g.step({p.position(), p.theta, u_ref, 0.3, 0.0}, obstacles);
    benchmark::DoNotOptimize(out);
  }
}
BENCHMARK(BM_GuidanceStepOfTheSession);

/// The reply: cleared for reuse and filled from the step's result.
void BM_ReplyFill(benchmark::State& state) {
  Ready& r = ready();
  const PilotResult res = r.session->guide(convert::from_proto(a_command()));
  v1::GuidanceReply reply;
  for (auto _ : state) {
    convert::clear_for_reuse(&reply);
    reply.set_seq(12345);
    convert::fill(res, &reply);
    benchmark::DoNotOptimize(reply);
  }
}
BENCHMARK(BM_ReplyFill);

/// What gRPC does with the messages themselves (its part, not conav's): parse the command,
/// serialize the reply.
void BM_ProtobufParseAndSerialize(benchmark::State& state) {
  Ready& r = ready();
  const std::string wire = a_command().SerializeAsString();
  v1::PilotCommand c;
  v1::GuidanceReply reply;
  convert::fill(r.session->guide(convert::from_proto(a_command())), &reply);
  std::string out;
  for (auto _ : state) {
    c.ParseFromString(wire);
    reply.SerializeToString(&out);
    benchmark::DoNotOptimize(out);
  }
}
BENCHMARK(BM_ProtobufParseAndSerialize);

}  // namespace
}  // namespace conav::session
