// The live Foxglove endpoint with Foxglove's own client: conav-server with foxglove_listen,
// npm's @foxglove/ws-protocol FoxgloveClient (tests/browser/foxglove_client.mjs) connected
// once with each subprotocol name, a session created and driven to its goal by conav-robot
// and conav-station while a third client subscribes to everything and never reads, then
// closed: both see it advertised, decode every message with the advertised schemas, watch
// the robot move to the goal at >= 10 Hz, and see it unadvertised. Clients that break the
// protocol get status messages, and a handshake without a known subprotocol is refused.
#include <algorithm>
#include <cmath>
#include <filesystem>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/integration/process.h"
#include "tests/integration/recording_readers.h"

namespace conav::testing {
namespace {

using nlohmann::json;

const std::string kServer = CONAV_SERVER_PATH;
const std::string kCtl = CONAV_CTL_PATH;
const std::string kRobot = CONAV_ROBOT_PATH;
const std::string kStation = CONAV_STATION_PATH;

ChildProcess foxglove_client(const std::string& url, const std::string& subprotocol,
                             const std::string& mode = "") {
  std::vector<std::string> argv = {node_path(), kBrowserDir + "/foxglove_client.mjs", url,
                                   subprotocol, "120"};
  if (!mode.empty()) argv.push_back(mode);
  return ChildProcess(argv);
}

TEST(FoxgloveTest, EachSubprotocolSeesASessionDriveToItsGoalAndGoAway) {
  ASSERT_TRUE(std::filesystem::exists(kBrowserDir + "/node_modules/@foxglove/ws-protocol"))
      << "npm packages missing: run deploy/install-deps.sh";
  ChildProcess server({kServer, "--listen", "127.0.0.1:0", "--metrics-listen", "off",
                       "--foxglove-listen", "127.0.0.1:0", "--store", test_store()});
  const std::string address = start_server(server);
  const std::string line = server.read_line();
  const std::string prefix = "conav-server: Foxglove WebSocket on ";
  ASSERT_EQ(line.rfind(prefix, 0), 0u) << line;
  const std::string url = line.substr(prefix.size());

  // Refused: no subprotocol it speaks. Then a client that breaks the protocol.
  const json refused = node("foxglove_client.mjs", url + " bogus.v1 10");
  EXPECT_EQ(refused.value("refused", 0), 400) << refused.dump();
  EXPECT_NE(refused.value("body", "").find("foxglove.websocket.v1"), std::string::npos);
  ChildProcess garbage = foxglove_client(url, "foxglove.websocket.v1", "--garbage");
  ASSERT_EQ(garbage.read_line(30'000), "ready");
  const json bad = json::parse(garbage.read_line(30'000));
  ASSERT_GE(bad["statuses"].size(), 5u) << bad.dump();
  for (const json& s : bad["statuses"]) EXPECT_GE(s["level"].get<int>(), 1) << s.dump();
  EXPECT_NE(bad["statuses"][0]["message"].get<std::string>().find("not JSON"), std::string::npos);
  EXPECT_NE(bad["statuses"][1]["message"].get<std::string>().find("no channel 4000000"),
            std::string::npos);

  ChildProcess spec = foxglove_client(url, "foxglove.websocket.v1");
  ChildProcess sdk = foxglove_client(url, "foxglove.sdk.v1");
  ASSERT_EQ(spec.read_line(30'000), "ready");
  ASSERT_EQ(sdk.read_line(30'000), "ready");
  const ProcessResult made = run_process(kCtl + " --server " + address +
                                         " --json create-session --turn-toward-safe-velocity");
  ASSERT_EQ(made.exit_code, 0) << made.err;
  const json created = json::parse(made.out);
  const std::string id = created["session_id"], token = created["token"];
  const double goal_x = created["info"]["goal"]["x_m"], goal_y = created["info"]["goal"]["y_m"];
  ChildProcess slow = foxglove_client(url, "foxglove.websocket.v1", "--slow");
  ASSERT_EQ(slow.read_line(30'000), "ready");
  {
    ChildProcess robot({kRobot, "--server", address, "--session", id, "--token", token});
    ChildProcess station(
        {kStation, "--server", address, "--session", id, "--token", token, "--exit-at-goal"});
    EXPECT_EQ(station.wait(90'000), 0) << "the drive ends at the goal, a client that never "
                                          "reads notwithstanding";
  }
  ASSERT_EQ(
      run_process(kCtl + " --server " + address + " close " + id + " --token " + token).exit_code,
      0);
  const std::string base = "/conav/" + id + "/";
  for (auto* client : {&spec, &sdk}) {
    const json seen = json::parse(client->read_line(30'000));
    SCOPED_TRACE(seen["subprotocol"].dump());
    EXPECT_EQ(seen["ended"], "unadvertised");
    EXPECT_TRUE(seen["errors"].empty()) << seen["errors"].dump();
    EXPECT_TRUE(seen["decode_errors"].empty()) << seen["decode_errors"].dump();
    EXPECT_NE(seen["server_info"]["name"].get<std::string>().find("conav-server"),
              std::string::npos);
    for (const auto& [kind, schema] : {std::pair{"scene", "foxglove.SceneUpdate"},
                                       {"robot", "foxglove.PoseInFrame"},
                                       {"force", "foxglove.SceneUpdate"},
                                       {"guidance", "conav.v1.GuidanceReply"},
                                       {"command", "conav.v1.PilotCommand"}}) {
      const json& c = seen["channels"][base + kind];
      EXPECT_EQ(c["schemaName"], schema) << kind;
      EXPECT_EQ(c["encoding"], "protobuf");
      EXPECT_EQ(c["schemaEncoding"], "protobuf");
      EXPECT_GT(seen["counts"].value(base + kind, 0), 0) << kind << ": messages came";
    }
    EXPECT_EQ(seen["channels"]["/tf"]["schemaName"], "foxglove.FrameTransforms");
    // Advertised with the session; this robot has no laser, so no scan comes on it
    // (LaserTest drives one that has).
    EXPECT_EQ(seen["channels"][base + "scan"]["schemaName"], "foxglove.LaserScan");
    EXPECT_EQ(seen["counts"].value(base + "scan", 0), 0);
    EXPECT_EQ(seen["channels"][base + "camera"]["schemaName"], "foxglove.CompressedImage");
    EXPECT_EQ(seen["counts"].value(base + "camera", 0), 0) << "nor a camera";
    const json& robot = seen["robot"][base + "robot"];
    ASSERT_TRUE(robot.is_object()) << seen.dump();
    EXPECT_EQ(robot["frame"], "map");
    const double span_s = (robot["last_ns"].get<double>() - robot["first_ns"].get<double>()) * 1e-9;
    ASSERT_GT(span_s, 1.0);
    EXPECT_GE(robot["n"].get<double>() / span_s, 10.0) << "poses per second";
    std::printf("Foxglove client (%s): %.1f poses/s over %.1f s, %d scene updates, %d replies\n",
                seen["subprotocol"].get<std::string>().c_str(), robot["n"].get<double>() / span_s,
                span_s, seen["counts"].value(base + "scene", 0),
                seen["counts"].value(base + "guidance", 0));
    EXPECT_LT(std::hypot(robot["x"].get<double>() - goal_x, robot["y"].get<double>() - goal_y), 0.5)
        << "the robot's pose reaches the goal";
    for (const char* entity : {"/map", "/tree", "/path", "/live", "/force"}) {
      EXPECT_TRUE(std::find(seen["scene_entities"].begin(), seen["scene_entities"].end(),
                            id + entity) != seen["scene_entities"].end())
          << entity << " in " << seen["scene_entities"].dump();
    }
    EXPECT_TRUE(std::find(seen["tf_children"].begin(), seen["tf_children"].end(),
                          "map->" + id + "/base_link") != seen["tf_children"].end())
        << seen["tf_children"].dump();
    EXPECT_GT(seen["guidance_at_goal"].get<int>(), 0);
    EXPECT_GT(seen["command_seq_max"].get<int>(), 100);
    EXPECT_EQ(seen["unadvertised"].size(), 7u) << seen["unadvertised"].dump();
  }
  slow.signal(SIGTERM);
  server.signal(SIGTERM);
  EXPECT_EQ(server.wait(10'000), 0);
}

}  // namespace
}  // namespace conav::testing
