#include "server/app/server_config.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "server/config/param_fields.h"

namespace conav::app {
namespace {

using ::testing::HasSubstr;

std::string fields(const ServerConfig& c) {
  std::ostringstream s;
  s << c.listen << '|' << c.metrics_listen << '|' << c.log_level << '|' << c.params.planner_threads
    << '|' << c.params.pilot_timeout_s << '|' << c.params.max_sessions << '|'
    << c.params.max_tree_nodes;
  config::visit_planner_params(c.params.planner,
                               [&](const char* k, auto v) { s << '|' << k << v; });
  config::visit_guidance_params(c.params.guidance,
                                [&](const char* k, auto v) { s << '|' << k << v; });
  return s.str();
}

std::string error_of(const std::string& text) {
  try {
    parse_server_config(text, "server.yaml");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(ServerConfigTest, TheDeployedFileIsExactlyTheBuiltInDefault) {
  EXPECT_EQ(fields(load_server_config(std::string(CONAV_SOURCE_DIR) + "/deploy/server.yaml")),
            fields(default_server_config()));
}

TEST(ServerConfigTest, OverridesWhatItNames) {
  const ServerConfig c = parse_server_config(
      "listen: 0.0.0.0:6000\nserver:\n  planner_threads: 2\nguidance:\n  k_f: 4\n", "s.yaml");
  EXPECT_EQ(c.listen, "0.0.0.0:6000");
  EXPECT_EQ(c.params.planner_threads, 2u);
  EXPECT_DOUBLE_EQ(c.params.guidance.k_f, 4.0);
  EXPECT_EQ(c.params.planner.max_nodes, default_server_config().params.planner.max_nodes);
}

TEST(ServerConfigTest, RejectsWhatItDoesNotKnowOrAccept) {
  EXPECT_THAT(error_of("lisen: x\n"), HasSubstr("unknown key 'lisen'"));
  EXPECT_THAT(error_of("server:\n  threads: 2\n"), HasSubstr("unknown key 'threads' in server"));
  EXPECT_THAT(error_of("server:\n  planner_threads: 0\n"), HasSubstr("planner_threads"));
  EXPECT_THAT(error_of("server:\n  pilot_timeout_s: -1\n"), HasSubstr("pilot_timeout_s"));
  EXPECT_THAT(error_of("log_level: loud\n"), HasSubstr("log_level"));
  EXPECT_THAT(error_of("guidance:\n  k_f: nope\n"), HasSubstr("guidance.k_f must be a number"));
  EXPECT_THAT(error_of("[1, 2]\n"), HasSubstr("not a server config"));
}

}  // namespace
}  // namespace conav::app
