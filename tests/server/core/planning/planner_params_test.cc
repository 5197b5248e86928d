#include "server/core/planning/planner_params.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace conav::planning {
namespace {

using ::testing::HasSubstr;

std::string error_of(void (*mutate)(PlannerParams&)) {
  PlannerParams p;
  mutate(p);
  try {
    validate(p);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(PlannerParamsTest, DefaultsAreValid) { EXPECT_NO_THROW(validate(PlannerParams{})); }

TEST(PlannerParamsTest, EachRangeIsChecked) {
  EXPECT_THAT(error_of([](PlannerParams& p) { p.clearance_m = -1; }), HasSubstr("clearance_m"));
  EXPECT_THAT(error_of([](PlannerParams& p) { p.max_extend_m = 0; }), HasSubstr("max_extend_m"));
  EXPECT_THAT(error_of([](PlannerParams& p) { p.rewire_gamma = NAN; }), HasSubstr("rewire_gamma"));
  EXPECT_THAT(error_of([](PlannerParams& p) { p.max_rewire_radius = -2; }),
              HasSubstr("max_rewire_radius"));
  EXPECT_THAT(error_of([](PlannerParams& p) { p.nearest_candidates = 0; }),
              HasSubstr("nearest_candidates"));
  EXPECT_THAT(error_of([](PlannerParams& p) { p.max_nodes = 1; }), HasSubstr("max_nodes"));
  EXPECT_THAT(error_of([](PlannerParams& p) { p.max_time_s = INFINITY; }), HasSubstr("max_time_s"));
  EXPECT_THAT(error_of([](PlannerParams& p) { p.start_bias = 1.0; }), HasSubstr("start_bias"));
  EXPECT_THAT(error_of([](PlannerParams& p) { p.steering.step_m = 0; }), HasSubstr("step_m"));
}

}  // namespace
}  // namespace conav::planning
