// conav-server, conav-ctl and conav-mock as real processes over loopback.
#include <signal.h>

#include <algorithm>
#include <fstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "server/config/map_yaml.h"
#include "server/core/geometry/distance_field.h"
#include "tests/integration/process.h"

namespace conav::testing {
namespace {

using nlohmann::json;
using ::testing::HasSubstr;
using ::testing::Not;

const std::string kServer = CONAV_SERVER_PATH;
const std::string kCtl = CONAV_CTL_PATH;
const std::string kMock = CONAV_MOCK_PATH;
const std::string kLoad = CONAV_LOAD_PATH;

class ServerProcessTest : public ::testing::Test {
 protected:
  void SetUp() override {
    server_ = std::make_unique<ChildProcess>(std::vector<std::string>{
        kServer, "--listen", "127.0.0.1:0", "--metrics-listen", "off", "--store", test_store()});
    address_ = start_server(*server_);
  }
  void TearDown() override {
    server_->signal(SIGTERM);
    EXPECT_EQ(server_->wait(5000), 0) << "a clean exit on SIGTERM";
  }
  std::string ctl(const std::string& args) { return kCtl + " --server " + address_ + " " + args; }

  std::unique_ptr<ChildProcess> server_;
  std::string address_;
};

TEST_F(ServerProcessTest, EightMockSessionsReachTheGoalWithoutCollision) {
  const ProcessResult r = run_process(kMock + " --server " + address_ + " --sessions 8 --json");
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j["sessions"], 8);
  EXPECT_EQ(j["reached_goal"], 8);
  EXPECT_EQ(j["collisions"], 0);
  EXPECT_EQ(j["failed"], 0);
  EXPECT_GT(j["min_clearance_m"].get<double>(), 0.0);
  for (const json& s : j["per_session"]) EXPECT_GT(s["commands"].get<int>(), 100);
}

TEST_F(ServerProcessTest, CtlCreatesListsWatchesAndClosesSessions) {
  EXPECT_THAT(run_process(ctl("health")).out, HasSubstr("SERVING"));
  EXPECT_THAT(run_process(ctl("health --service conav.v1.CoNav")).out, HasSubstr("SERVING"));
  const ProcessResult unknown = run_process(ctl("health --service no.such.Service"));
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_THAT(unknown.err, HasSubstr("NOT_FOUND"));
  const ProcessResult created = run_process(ctl("--json create-session --scenario trap --seed 3"));
  ASSERT_EQ(created.exit_code, 0) << created.err;
  const json c = json::parse(created.out);
  ASSERT_TRUE(c.contains("session_id") && c.contains("token") && c.contains("watch_token"));
  const std::string id = c["session_id"], token = c["token"], watch_token = c["watch_token"];
  const ProcessResult list = run_process(ctl("--json list"));
  EXPECT_THAT(list.out, HasSubstr(id));
  const ProcessResult watch = run_process(ctl("watch " + id + " --count 2 --token " + watch_token));
  EXPECT_EQ(watch.exit_code, 0) << watch.err;
  const ProcessResult unwatched = run_process(ctl("watch " + id + " --count 2"));
  EXPECT_EQ(unwatched.exit_code, 2);
  EXPECT_THAT(unwatched.err, HasSubstr("UNAUTHENTICATED"));
  const ProcessResult get = run_process(ctl("--json get " + id + " --token " + watch_token));
  EXPECT_EQ(json::parse(get.out)["map_id"], "trap");
  const ProcessResult wrong = run_process(ctl("close " + id + " --token nope"));
  EXPECT_EQ(wrong.exit_code, 2);
  EXPECT_THAT(wrong.err, HasSubstr("UNAUTHENTICATED"));
  const ProcessResult watcher_closes = run_process(ctl("close " + id + " --token " + watch_token));
  EXPECT_EQ(watcher_closes.exit_code, 2);
  EXPECT_THAT(watcher_closes.err, HasSubstr("PERMISSION_DENIED"));
  EXPECT_EQ(run_process(ctl("close " + id + " --token " + token)).exit_code, 0);
  const ProcessResult gone = run_process(ctl("get " + id + " --token " + watch_token));
  EXPECT_EQ(gone.exit_code, 2);
  EXPECT_THAT(gone.err, HasSubstr("NOT_FOUND"));
  const ProcessResult bad = run_process(ctl("create-session --start 3,5.2,0"));
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_THAT(bad.err, HasSubstr("INVALID_ARGUMENT"));
}

TEST_F(ServerProcessTest, LoadAlternatesServerAndEchoRoundsAndReportsTheirMedians) {
  const ProcessResult r = run_process(kLoad + " --server " + address_ +
                                      " --sessions 2 --rate-hz 200 --duration-s 0.3 --rounds 3 "
                                      "--json");
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j["rounds"], 3);
  for (const char* key :
       {"round_p50_us", "round_p99_us", "round_echo_p50_us", "round_echo_p99_us"}) {
    ASSERT_EQ(j[key].size(), 3u) << key;
  }
  // Today's keys are the medians over the rounds.
  std::vector<double> p99 = j["round_p99_us"].get<std::vector<double>>();
  std::sort(p99.begin(), p99.end());
  EXPECT_DOUBLE_EQ(j["p99_us"].get<double>(), p99[1]);
  std::vector<double> echo = j["round_echo_p99_us"].get<std::vector<double>>();
  std::sort(echo.begin(), echo.end());
  EXPECT_DOUBLE_EQ(j["p99_ratio"].get<double>(), p99[1] / echo[1]);
  EXPECT_EQ(j["total_received"], j["total_sent"]);
  EXPECT_EQ(j["total_sent"], 3 * 2 * 60);

  // An echo server started on its own, and a run without any.
  ChildProcess echo_server({kLoad, "serve-echo", "--listen", "127.0.0.1:0"});
  const std::string line = echo_server.read_line();
  ASSERT_THAT(line, HasSubstr("echo listening on 127.0.0.1:"));
  const std::string echo_address = line.substr(line.rfind(' ') + 1);
  const ProcessResult with = run_process(kLoad + " --server " + address_ + " --echo-server " +
                                         echo_address + " --duration-s 0.2 --json");
  ASSERT_EQ(with.exit_code, 0) << with.err;
  EXPECT_GT(json::parse(with.out)["echo_received"].get<double>(), 0);
  echo_server.signal(SIGTERM);
  EXPECT_EQ(echo_server.wait(5000), 0);
  const ProcessResult none =
      run_process(kLoad + " --server " + address_ + " --no-echo --duration-s 0.2 --json");
  ASSERT_EQ(none.exit_code, 0) << none.err;
  EXPECT_FALSE(json::parse(none.out).contains("p99_ratio"));
}

// A SLAM map through conav-ctl: up in parts, listed, back as a map_server pair map_server
// loads as the same grid, a session on it, all kept across a restart; a bad file stores
// nothing.
TEST(GridMapProcessTest, AGridMapGoesUpComesBackAsAMapServerPairAndOutlivesARestart) {
  const std::string office = CONAV_SOURCE_DIR "/deploy/maps/office.yaml";
  const std::string store = test_store();
  auto server = std::make_unique<ChildProcess>(std::vector<std::string>{
      kServer, "--listen", "127.0.0.1:0", "--metrics-listen", "off", "--store", store});
  std::string address = start_server(*server);
  const auto ctl = [&](const std::string& args) {
    return run_process(kCtl + " --server " + address + " " + args);
  };
  const ProcessResult up = ctl("upload-map " + office);
  ASSERT_EQ(up.exit_code, 0) << up.err;
  const std::string id = up.out.substr(0, up.out.find('\n'));
  EXPECT_THAT(id, ::testing::StartsWith("map-"));
  EXPECT_THAT(ctl("maps").out, HasSubstr(id + "  office"));
  EXPECT_THAT(ctl("maps").out, HasSubstr("grid 660 x 460 cells of 0.05 m"));
  const ProcessResult session = ctl("--json create-session --map " + office + " --nodes 2000");
  ASSERT_EQ(session.exit_code, 0) << session.err;
  const json made = json::parse(session.out);

  const std::string bad = temp_path("bad.yaml");
  {
    std::ofstream(bad) << "image: " CONAV_SOURCE_DIR "/deploy/maps/office.pgm\n"
                       << "resolution: 0.05\norigin: [0, 0, 0]\nfree_thresh: 0.7\n";
  }
  const ProcessResult refused = ctl("upload-map " + bad);
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_THAT(refused.err, HasSubstr("free_thresh"));
  EXPECT_EQ(std::count(refused.err.begin(), refused.err.end(), '\n'), 1) << refused.err;

  server->signal(SIGTERM);
  ASSERT_EQ(server->wait(5000), 0);
  server = std::make_unique<ChildProcess>(std::vector<std::string>{
      kServer, "--listen", "127.0.0.1:0", "--metrics-listen", "off", "--store", store});
  address = start_server(*server);
  const ProcessResult maps = ctl("maps");
  EXPECT_EQ(std::count(maps.out.begin(), maps.out.end(), '\n'), 4)
      << "default, trap, and office twice (uploaded, and by create-session): " << maps.out;
  const std::string pgm = temp_path("back.pgm");
  const std::string yaml = pgm.substr(0, pgm.size() - 3) + "yaml";
  const ProcessResult back = ctl("get-map " + id + " --pgm " + pgm);
  ASSERT_EQ(back.exit_code, 0) << back.err;
  const config::MapDocument original = config::load_map_file(office);
  const config::MapDocument written = config::load_map_file(yaml);
  ASSERT_TRUE(written.map.grid);
  EXPECT_EQ(written.map.grid->grid().cells, original.map.grid->grid().cells);
  EXPECT_EQ(written.map.grid->grid().origin, original.map.grid->grid().origin);
  EXPECT_EQ(written.name, "office");
  EXPECT_THAT(read_text(yaml), HasSubstr("mode: trinary"));
  const ProcessResult get = ctl("get " + made["session_id"].get<std::string>() + " --token " +
                                made["token"].get<std::string>());
  EXPECT_EQ(get.exit_code, 0) << "the session on the grid came back: " << get.err;
  server->signal(SIGTERM);
  EXPECT_EQ(server->wait(5000), 0);
}

TEST(ServerProcessErrorsTest, ClientsExplainAMissingServer) {
  const ProcessResult ctl = run_process(kCtl + " --server 127.0.0.1:1 list");
  EXPECT_EQ(ctl.exit_code, 2);
  EXPECT_THAT(ctl.err, HasSubstr("no conav-server answers at 127.0.0.1:1"));
  const ProcessResult mock = run_process(kMock + " --server 127.0.0.1:1");
  EXPECT_EQ(mock.exit_code, 2);
  const ProcessResult server =
      run_process(kServer + " --listen 127.0.0.1:0 --config /nonexistent.yaml");
  EXPECT_EQ(server.exit_code, 2);
  EXPECT_THAT(server.err, HasSubstr("--config"));
}

}  // namespace
}  // namespace conav::testing
