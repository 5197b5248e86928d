#include "server/app/server_config.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "server/config/param_fields.h"

namespace conav::app {
namespace {

using ::testing::HasSubstr;

std::string fields(const ServerConfig& c) {
  std::ostringstream s;
  s << c.listen << '|' << c.metrics_listen << '|' << c.log_level << '|' << c.insecure << '|'
    << c.store << '|' << c.tls.cert << '|' << c.tls.key << '|' << c.tls.client_ca << '|'
    << c.auth.api_keys_file << '|' << c.auth.trusted_proxies.size() << '|' << c.http_listen << '|'
    << c.foxglove_listen;
  visit_recording(c.recording, [&](const char* k, auto v) { s << '|' << k << v; });
  visit_server_params(c.params, [&](const char* k, auto v) { s << '|' << k << v; });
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

TEST(ServerConfigTest, TheStoreIsMemoryUnlessNamedAndTheSiteFileNamesSqlite) {
  EXPECT_EQ(default_server_config().store, "")
      << "in memory: tests and ad-hoc servers share nothing";
  EXPECT_EQ(parse_server_config("store: sqlite:///tmp/x.db", "s").store, "sqlite:///tmp/x.db");
  EXPECT_EQ(parse_server_config("store: postgresql://conav@db:5432/conav", "s").store,
            "postgresql://conav@db:5432/conav");
  EXPECT_THAT(error_of("store: redis://db"), HasSubstr("sqlite:///PATH or postgresql://"));
  const ServerConfig site =
      load_server_config(std::string(CONAV_SOURCE_DIR) + "/deploy/site/server.yaml");
  EXPECT_EQ(site.store, "sqlite:///var/lib/conav/sessions.db");
}

TEST(ServerConfigTest, ThePageAndRecordingsAreOffUnlessNamed) {
  const ServerConfig d = default_server_config();
  EXPECT_EQ(d.http_listen, "");
  EXPECT_EQ(d.recording.dir, "");
  const ServerConfig c = parse_server_config(
      "http_listen: 127.0.0.1:8080\nrecording:\n  dir: /tmp/r\n  all_sessions: true\n"
      "  max_file_mb: 5\n",
      "s.yaml");
  EXPECT_EQ(c.http_listen, "127.0.0.1:8080");
  EXPECT_EQ(c.recording.dir, "/tmp/r");
  EXPECT_TRUE(c.recording.all_sessions);
  EXPECT_DOUBLE_EQ(c.recording.max_file_mb, 5.0);
  EXPECT_THAT(error_of("recording:\n  path: /tmp\n"), HasSubstr("unknown key 'path' in recording"));
  EXPECT_THAT(error_of("recording:\n  snapshot_hz: 0\n"), HasSubstr("snapshot_hz"));
  EXPECT_THAT(error_of("recording:\n  camera_fps: 31\n"), HasSubstr("camera_fps"));
  EXPECT_THAT(error_of("recording:\n  camera_fps: .nan\n"), HasSubstr("camera_fps"));
  EXPECT_THAT(error_of("recording:\n  max_file_mb: -1\n"), HasSubstr("max_file_mb"));
  // Recordings in conav's profile unless the ROS 2 one is asked for.
  EXPECT_EQ(d.recording.profile, "conav");
  EXPECT_EQ(d.recording.cmd_vel_type, "twist");
  const ServerConfig ros2 =
      parse_server_config("recording:\n  profile: ros2\n  cmd_vel_type: twist-stamped\n", "s.yaml");
  EXPECT_EQ(ros2.recording.profile, "ros2");
  EXPECT_EQ(ros2.recording.cmd_vel_type, "twist-stamped");
  EXPECT_THAT(error_of("recording:\n  profile: rosbag\n"),
              HasSubstr("recording.profile must be conav or ros2, not 'rosbag'"));
  EXPECT_THAT(error_of("recording:\n  cmd_vel_type: stamped\n"),
              HasSubstr("recording.cmd_vel_type must be twist or twist-stamped"));
  // The page has no TLS: off loopback only when said so.
  ServerConfig open_page = parse_server_config("http_listen: 0.0.0.0:8080\n", "s.yaml");
  EXPECT_THAT(insecure_reason(open_page), HasSubstr("operator page in plaintext"));
  open_page.insecure = true;
  EXPECT_EQ(insecure_reason(open_page), "");
  // Foxglove's protocol has no credentials: loopback only, unless said so.
  EXPECT_EQ(d.foxglove_listen, "");
  EXPECT_EQ(parse_server_config("foxglove_listen: 127.0.0.1:0\n", "s").foxglove_listen,
            "127.0.0.1:0");
  ServerConfig open_foxglove = parse_server_config("foxglove_listen: 0.0.0.0:8765\n", "s.yaml");
  EXPECT_THAT(insecure_reason(open_foxglove), HasSubstr("no credentials"));
  EXPECT_THAT(insecure_reason(open_foxglove), HasSubstr("SSH tunnel"));
  open_foxglove.insecure = true;
  EXPECT_EQ(insecure_reason(open_foxglove), "");
  const ServerConfig site =
      load_server_config(std::string(CONAV_SOURCE_DIR) + "/deploy/site/server.yaml");
  EXPECT_EQ(insecure_reason(site), "") << "the site's page is on loopback";
  EXPECT_EQ(site.recording.dir, "/var/lib/conav/recordings");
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
  EXPECT_THAT(error_of("server:\n  planner_priority: realtime\n"),
              HasSubstr("planner_priority must be normal, batch or idle, got 'realtime'"));
  EXPECT_THAT(error_of("server:\n  background_priority: 5\n"),
              HasSubstr("background_priority must be normal, batch or idle"));
  EXPECT_THAT(error_of("log_level: loud\n"), HasSubstr("log_level"));
  EXPECT_THAT(error_of("guidance:\n  k_f: nope\n"), HasSubstr("guidance.k_f must be a number"));
  EXPECT_THAT(error_of("[1, 2]\n"), HasSubstr("not a server config"));
}

TEST(ServerConfigTest, TlsAuthAndTheInsecureSwitch) {
  const ServerConfig c = parse_server_config(
      "listen: 0.0.0.0:6000\ntls:\n  cert: a.pem\n  key: k.pem\n  client_ca: ca.pem\n"
      "auth:\n  api_keys_file: keys\n  trusted_proxies: [10.0.0.1, 10.0.0.2]\n",
      "s.yaml");
  EXPECT_TRUE(c.tls.enabled());
  EXPECT_EQ(c.tls.client_ca, "ca.pem");
  EXPECT_EQ(c.auth.api_keys_file, "keys");
  ASSERT_EQ(c.auth.trusted_proxies.size(), 2u);
  EXPECT_EQ(c.auth.trusted_proxies[1], "10.0.0.2");
  EXPECT_EQ(insecure_reason(c), "");
  EXPECT_THAT(error_of("tls:\n  cert: a.pem\n"), HasSubstr("go together"));
  EXPECT_THAT(error_of("tls:\n  client_ca: ca.pem\n"), HasSubstr("needs tls.cert"));
  EXPECT_THAT(error_of("tls:\n  crt: a.pem\n"), HasSubstr("unknown key 'crt' in tls"));
  EXPECT_THAT(error_of("auth:\n  trusted_proxies: 10.0.0.1\n"), HasSubstr("a list"));
  EXPECT_THAT(error_of("insecure: maybe\n"), HasSubstr("insecure must be true or false"));

  ServerConfig plain = default_server_config();
  EXPECT_EQ(insecure_reason(plain), "") << "loopback may be plaintext";
  plain.listen = "0.0.0.0:50051";
  EXPECT_THAT(insecure_reason(plain), HasSubstr("refusing to serve plaintext on 0.0.0.0:50051"));
  plain.tls.cert = "a.pem";
  plain.tls.key = "k.pem";
  EXPECT_THAT(insecure_reason(plain), HasSubstr("without API keys"));
  plain.tls = {};
  plain.insecure = true;
  EXPECT_EQ(insecure_reason(plain), "");
  for (const char* host : {"127.0.0.1:1", "127.8.9.10:1", "localhost:1", "[::1]:1"}) {
    EXPECT_TRUE(is_loopback_address(host)) << host;
  }
  for (const char* host : {"0.0.0.0:1", "10.0.0.1:1", "[::]:1", "example.com:1"}) {
    EXPECT_FALSE(is_loopback_address(host)) << host;
  }
}

// The readers' shared pattern the map and study fuzzers found broken: non-scalar keys.
TEST(ServerConfigTest, RejectsKeysThatAreNotPlainNames) {
  EXPECT_THAT(error_of("{a: 1}: 2\n"), HasSubstr("must be a plain name"));
  EXPECT_THAT(error_of("tls:\n  [cert]: a\n"), HasSubstr("must be a plain name"));
  EXPECT_THAT(error_of("server:\n  [x]: 1\n"), HasSubstr("must be a plain name"));
}

}  // namespace
}  // namespace conav::app
