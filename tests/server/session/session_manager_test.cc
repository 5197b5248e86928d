#include "server/session/session_manager.h"

#include <chrono>
#include <thread>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "server/core/planning/plan_tree.h"
#include "server/session/service_error.h"

namespace conav::session {
namespace {

using ::testing::HasSubstr;

ServerParams small() {
  planning::silence_planner_info_logs();
  ServerParams p;
  p.planner.max_nodes = 300;
  p.max_tree_nodes = 1000;
  return p;
}

SessionRequest request(const ServerParams& p) {
  const geometry::Scenario s = geometry::builtin_scenario("default");
  return {"default", s.start, s.goal, p.planner, p.guidance};
}

ErrorCode code_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const ServiceError& e) {
    return e.code();
  }
  ADD_FAILURE() << "no error";
  return ErrorCode::kUnavailable;
}

TEST(SessionManagerTest, TheRequestsParametersAreTheSessionsAndAreChecked) {
  const ServerParams p = small();
  SteadyClock clock;
  SessionManager m(p, clock);
  SessionRequest r = request(p);
  r.planner.max_nodes = p.max_tree_nodes + 1;
  EXPECT_EQ(code_of([&] { m.create(r); }), ErrorCode::kInvalidArgument);
  r = request(p);
  r.guidance.k_f = -1.0;
  EXPECT_EQ(code_of([&] { m.create(r); }), ErrorCode::kInvalidArgument);
  r = request(p);
  r.guidance.mode = guidance::GuidanceMode::kDirect;
  EXPECT_EQ(code_of([&] { m.create(r); }), ErrorCode::kInvalidArgument);
  r = request(p);
  r.map_id = "nowhere";
  EXPECT_EQ(code_of([&] { m.create(r); }), ErrorCode::kNotFound);
  r = request(p);
  const SessionManager::Created c = m.create(r);
  EXPECT_EQ(c.session->info().state, SessionState::kPlanning);
  EXPECT_EQ(m.authorize(c.id, c.token), c.session);
  EXPECT_EQ(code_of([&] { m.authorize(c.id, c.token + "0"); }), ErrorCode::kUnauthenticated);
}

TEST(SessionManagerTest, TheServersOwnTreeSizeMustFitItsLimit) {
  ServerParams p = small();
  p.planner.max_nodes = p.max_tree_nodes + 1;
  EXPECT_THROW(validate(p), std::invalid_argument);
}

}  // namespace
}  // namespace conav::session
