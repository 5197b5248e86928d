// conav-mock's session driver against a real in-process server, and the study's trial on the
// same tree with the same pilot: their outcomes must agree.
#include "clients/mock/mock_session.h"

#include <cmath>

#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>

#include "server/core/planning/plan_tree.h"
#include "server/core/sim/trial.h"
#include "server/service/conav_service.h"

namespace conav::mock {
namespace {

TEST(MockSessionTest, EndsWhereTheStudysTrialOnTheSameTreeEnds) {
  planning::silence_planner_info_logs();
  const sim::StudyParams study = sim::StudyParams::defaults();
  session::ServerParams p;
  p.planner = study.planner;
  p.guidance = study.guidance;
  session::SteadyClock clock;
  session::SessionManager manager(p, clock);
  service::CoNavService service(manager);
  grpc::ServerBuilder b;
  int port = 0;
  b.AddListeningPort("127.0.0.1:0", grpc::InsecureServerCredentials(), &port);
  b.RegisterService(&service);
  auto server = b.BuildAndStart();
  ASSERT_NE(port, 0);
  auto stub = v1::CoNav::NewStub(
      grpc::CreateChannel("127.0.0.1:" + std::to_string(port), grpc::InsecureChannelCredentials()));
  const geometry::Scenario scenario = geometry::builtin_scenario("default");
  MockOptions o;
  o.sim = study.sim;
  o.seed = 3;
  const MockResult mock = run_mock_session(*stub, scenario, o, true);
  service.begin_shutdown();
  server->Shutdown(std::chrono::system_clock::now() + std::chrono::seconds(1));
  ASSERT_FALSE(mock.failed) << mock.error;

  // The same tree (same map, goal, parameters and seed: bit for bit) and the same pilot.
  sim::TrialEnvironment env;
  env.scenario = scenario;
  planning::PlannerParams pp = study.planner;
  pp.seed = o.seed;
  env.tree = planning::plan_tree(scenario, pp).tree;
  ASSERT_EQ(env.tree->tree().size(), static_cast<std::size_t>(mock.tree.nodes_size()));
  const sim::TrialResult trial =
      sim::run_trial(env, guidance::GuidanceMode::kClfCbf, sim::PilotKind::kAgreeable, study, true);

  EXPECT_TRUE(mock.reached_goal);
  EXPECT_TRUE(trial.metrics.reached_goal);
  EXPECT_FALSE(mock.collided);
  // The mock's robot acts on each command a step or two later than the study's (it learns
  // the command from the server), so the runs may differ by a few 10 ms steps, not more.
  // Measured: 13.69 s against 13.71 s, clearance 0.2347 m against 0.2348 m.
  EXPECT_NEAR(mock.time_s, trial.metrics.time_s, 0.1);
  EXPECT_NEAR(mock.min_clearance_m, trial.metrics.min_clearance_m, 0.005);
  EXPECT_EQ(mock.path_switches, trial.metrics.path_switches);
  std::printf("mock: %.2f s, clearance %.4f m; trial: %.2f s, clearance %.4f m\n", mock.time_s,
              mock.min_clearance_m, trial.metrics.time_s, trial.metrics.min_clearance_m);
}

}  // namespace
}  // namespace conav::mock
