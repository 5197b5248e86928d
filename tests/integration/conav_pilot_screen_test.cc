// The pilot's screen as the seed's pilot had it: the robot's camera, first person, and nothing
// of the tree. The whole way as processes: conav-sim-robot renders its camera (the default
// scenario's room) and paints each frame's capture time into its pixels; conav-robot streams
// it to the session; conav-station (its link through conav-relay when a delay is asked)
// serves the screen; Debian's headless Chromium opens it and, for every frame it paints,
// reads the capture time back from the canvas (tests/browser/pilot_screen.mjs) and records
// capture -> painted. CI runs it at 0 and 150 ms one way, briefly; the study at 0, 150 and
// 300 ms, with the camera's bandwidth binding and not, is
// tests/benchmarks/pilot_screen_study.sh.
#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <thread>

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
const std::string kSimRobot = CONAV_SIM_ROBOT_PATH;
const std::string kRelay = CONAV_RELAY_PATH;

struct ScreenCase {
  int delay_ms = 0;            ///< One way, on the station's link (conav-relay).
  int camera_max_kbps = 4000;  ///< conav-robot's (4000, its default, does not bind).
  int seconds = 6;             ///< How long the browser measures.
  bool show_path = false;
  std::string screenshot;
  bool camera = true;          ///< Off: no camera anywhere (the baseline of the camera's cost).
  bool browser = true;         ///< Off: the station reads the frames, no page shows them.
  bool operator_page = false;  ///< Then the operator page too (operator_camera.mjs).
};

struct ScreenRun {
  json seen;           ///< pilot_screen.mjs's findings.
  json operator_seen;  ///< operator_camera.mjs's, with operator_page.
  double round_trip_p50_ms = -1, round_trip_p99_ms = -1;  ///< The station's, at its exit.
  double robot_p50_ms = -1, robot_p99_ms = -1;  ///< conav-robot's odometry -> drive command.
  std::vector<std::string> station_lines, robot_lines;
};

/// The rig, up for one case: the robot at the default scenario's start, driven by the
/// station's simulated pilot while the browser watches the screen.
ScreenRun run_screen(const ScreenCase& c, const std::string& name) {
  ::setenv("CYCLONEDDS_URI", "file://" CONAV_SOURCE_DIR "/deploy/cyclonedds.xml", 1);
  ScreenRun run;
  const std::string config = temp_path("screen_" + name + ".yaml");
  std::ofstream(config) << (c.operator_page ? "http_listen: 127.0.0.1:0\n" : "{}\n");
  ChildProcess server({kServer, "--config", config, "--listen", "127.0.0.1:0", "--metrics-listen",
                       "off", "--store", test_store()});
  const std::string address = start_server(server);
  const std::string page_line = c.operator_page ? server.read_line() : "";
  const ProcessResult made = run_process(kCtl + " --server " + address +
                                         " --json create-session --turn-toward-safe-velocity");
  EXPECT_EQ(made.exit_code, 0) << made.err;
  if (made.exit_code != 0) return run;
  const json j = json::parse(made.out);
  const std::string id = j["session_id"], token = j["token"], watch = j["watch_token"];
  const std::string ns = "/conav_screen_" + name;
  const std::string camera_topic = c.camera ? ns + "/camera" : "";
  ChildProcess sim({kSimRobot, "--scenario", "default", "--odom-topic", ns + "/odom",
                    "--cmd-vel-topic", ns + "/cmd_vel", "--scan-topic", ns + "/scan",
                    "--camera-topic", camera_topic, "--camera-hz", "15"});
  ChildProcess robot({kRobot, "--server", address, "--session", id, "--token", token, "--base",
                      "dds", "--odom-topic", ns + "/odom", "--cmd-vel-topic", ns + "/cmd_vel",
                      "--scan-topic", "", "--camera-topic", camera_topic, "--camera-max-kbps",
                      std::to_string(c.camera_max_kbps)});
  std::unique_ptr<ChildProcess> relay;
  std::string station_server = address;
  if (c.delay_ms > 0) {
    relay = std::make_unique<ChildProcess>(
        std::vector<std::string>{kRelay, "--listen", "127.0.0.1:0", "--target", address,
                                 "--delay-ms", std::to_string(c.delay_ms)});
    const std::string listening = relay->read_line(5000);
    const std::string prefix = "conav-relay: listening on ";
    EXPECT_EQ(listening.rfind(prefix, 0), 0u) << listening;
    station_server = listening.substr(prefix.size());
  }
  std::vector<std::string> station_args{kStation, "--server", station_server, "--session",
                                        id,       "--token",  token};
  if (c.camera) station_args.insert(station_args.end(), {"--screen-listen", "127.0.0.1:0"});
  if (c.show_path) station_args.push_back("--screen-show-path");
  ChildProcess station(station_args);
  if (c.camera) {
    const std::string said = station.read_line(10'000);
    const std::string prefix = "conav-station: pilot's screen on ";
    EXPECT_EQ(said.rfind(prefix, 0), 0u) << said;
    if (said.rfind(prefix, 0) == 0 && c.browser) {
      const std::string url = said.substr(prefix.size());
      const std::string shot =
          c.screenshot.empty() ? temp_path("screen_" + name + ".png") : c.screenshot;
      run.seen = node("pilot_screen.mjs", url + " " + std::to_string(c.seconds) + " " + shot);
    }
  }
  if (!c.camera || !c.browser) std::this_thread::sleep_for(std::chrono::seconds(c.seconds));
  if (c.operator_page) {
    const std::string page_prefix = "conav-server: operator page on ";
    EXPECT_EQ(page_line.rfind(page_prefix, 0), 0u) << page_line;
    run.operator_seen =
        node("operator_camera.mjs", page_line.substr(page_prefix.size()) + " " + id + " " + watch);
  }
  station.signal(SIGTERM);
  for (std::string l; !(l = station.read_line(5000)).empty();) run.station_lines.push_back(l);
  EXPECT_EQ(station.wait(5000), 0);
  for (const std::string& l : run.station_lines) {
    double p50_us = 0, p99_us = 0;
    if (std::sscanf(l.c_str(), "conav-station: round trip p50 %lf us, p99 %lf us", &p50_us,
                    &p99_us) == 2) {
      run.round_trip_p50_ms = p50_us / 1e3;
      run.round_trip_p99_ms = p99_us / 1e3;
    }
  }
  robot.signal(SIGTERM);
  for (std::string l; !(l = robot.read_line(5000)).empty();) run.robot_lines.push_back(l);
  EXPECT_EQ(robot.wait(5000), 0);
  for (const std::string& l : run.robot_lines) {
    double p50_us = 0, p99_us = 0;
    if (std::sscanf(l.c_str(), "conav-robot: odometry -> drive command p50 %lf us, p99 %lf us",
                    &p50_us, &p99_us) == 2) {
      run.robot_p50_ms = p50_us / 1e3;
      run.robot_p99_ms = p99_us / 1e3;
    }
  }
  sim.signal(SIGTERM);
  EXPECT_EQ(sim.wait(5000), 0);
  if (relay) relay->signal(SIGTERM);
  server.signal(SIGTERM);
  EXPECT_EQ(server.wait(5000), 0);
  return run;
}

/// One line of the latency table.
void print_row(const ScreenCase& c, const ScreenRun& r) {
  const json& s = r.seen;
  std::printf(
      "pilot screen: %3d ms one way, camera-max-kbps %4d: capture -> painted p50 %.1f ms, p99 "
      "%.1f ms; %.1f frames/s painted over %.1f s (%d painted, %d skipped); pilot round trip "
      "p50 %.1f ms, p99 %.1f ms\n",
      c.delay_ms, c.camera_max_kbps, s["latency_ms"].value("p50", -1.0),
      s["latency_ms"].value("p99", -1.0), s.value("painted_per_s", 0.0), s.value("seconds", 0.0),
      s.value("painted", 0), s.value("frames_skipped", 0), r.round_trip_p50_ms,
      r.round_trip_p99_ms);
  if (s.contains("parts_p50_ms")) {
    const json& p = s["parts_p50_ms"];
    std::printf(
        "pilot screen:   of which p50: capture -> at the page %.1f ms, decode %.1f ms, "
        "to painted %.1f ms\n",
        p.value("arrived", -1.0), p.value("decode", -1.0), p.value("paint", -1.0));
  }
}

/// What every case must show, however loaded the machine: frames painted, each one's time
/// read from its pixels, newer each time, and never painted before it was taken.
void expect_frames_painted(const ScreenRun& r) {
  const json& s = r.seen;
  ASSERT_TRUE(s.contains("painted")) << s.dump();
  EXPECT_FALSE(s.contains("error")) << s.dump();
  EXPECT_TRUE(s["console_errors"].empty()) << s["console_errors"].dump();
  EXPECT_GT(s["painted"].get<int>(), 10);
  EXPECT_EQ(s["misread"], 0) << "every painted strip reads back, its complement agreeing";
  EXPECT_TRUE(s["numbers_increasing"].get<bool>()) << "each frame newer than the last";
  EXPECT_GT(s["latency_ms"]["min"].get<double>(), 0.0) << "one machine, one clock";
}

TEST(PilotScreenTest, ThePilotSeesTheCameraAndTheBrowserReadsWhenEachFrameWasTaken) {
  ASSERT_TRUE(std::filesystem::exists(kBrowserDir + "/node_modules/puppeteer-core"))
      << "npm packages missing: run deploy/install-deps.sh";
  ScreenCase direct;
  direct.show_path = true;
  direct.operator_page = true;
  const char* keep = std::getenv("CONAV_SCREENSHOT");  // Where the README's picture is made.
  if (keep) direct.screenshot = keep;
  const ScreenRun r = run_screen(direct, "direct");
  expect_frames_painted(r);
  print_row(direct, r);
  const json& s = r.seen;
  // The camera runs at 15 frames a second; the screen paints most of them (the study's
  // goal is 90 %; here half, so a busy CI machine does not fail it).
  EXPECT_GT(s["painted_per_s"].get<double>(), 7.5);
  EXPECT_LT(s["painted_per_s"].get<double>(), 16.0) << "no more than the camera's 15 a second";
  // One status line, quiet: the link's round trip and the set-point's age.
  ASSERT_FALSE(s["status_lines"].empty());
  const std::string line = s["status_lines"].back();
  EXPECT_NE(line.find("link "), std::string::npos) << line;
  EXPECT_NE(line.find("set-point "), std::string::npos) << line;
  EXPECT_EQ(line.find("no camera"), std::string::npos) << line;
  // --screen-show-path: the path ahead, drawn.
  EXPECT_TRUE(s["path_shown"].get<bool>());
  EXPECT_GT(s["path_points"].get<int>(), 1);
  EXPECT_EQ(s["foreign_origin_status"], 403) << "a page from elsewhere gets no camera";
  // The operator page shows the same camera beside the map, at its own 10 frames a second at
  // most: the frame drawn is the one whose capture time the server sent with it.
  const json& op = r.operator_seen;
  EXPECT_TRUE(op["console_errors"].empty()) << op.dump();
  ASSERT_TRUE(op.value("shown", false)) << op.dump();
  EXPECT_EQ(op["width"], 320);
  EXPECT_EQ(op["height"], 240);
  ASSERT_TRUE(op["painted_stamp_us"].is_number()) << op.dump();
  EXPECT_NEAR(op["painted_stamp_us"].get<double>() * 1e-6, op["header_stamp_s"].get<double>(),
              2e-6);
  EXPECT_GT(op["frames_per_s"].get<double>(), 2.0);
  EXPECT_LE(op["frames_per_s"].get<double>(), 11.0) << "LatestCameras keeps 10 a second";
  bool counted = false;
  for (const std::string& l : r.robot_lines)
    counted = counted || l.rfind("conav-robot: camera: ", 0) == 0;
  EXPECT_TRUE(counted) << "conav-robot accounts for its frames";

  // 150 ms each way on the station's link: every frame crosses it once, so none is painted
  // sooner than 150 ms after it was taken; and the pilot's round trip is at least 300 ms.
  ScreenCase far;
  far.delay_ms = 150;
  const ScreenRun f = run_screen(far, "far");
  expect_frames_painted(f);
  print_row(far, f);
  EXPECT_GE(f.seen["latency_ms"]["min"].get<double>(), 150.0);
  EXPECT_GT(f.seen["painted_per_s"].get<double>(), 7.5) << "the delay costs latency, not rate";
  EXPECT_GE(f.round_trip_p50_ms, 300.0);
}

TEST(PilotScreenTest, AScreenBeyondLoopbackIsRefusedUnlessAskedFor) {
  const ProcessResult r = run_process(kStation +
                                      " --server 127.0.0.1:1 --session s --token t --screen-listen "
                                      "0.0.0.0:0");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--screen-insecure"), std::string::npos) << r.err;
  const ProcessResult bad =
      run_process(kStation +
                  " --server 127.0.0.1:1 --session s --token t --screen-listen "
                  "127.0.0.1");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("--screen-listen must be HOST:PORT"), std::string::npos) << bad.err;
}

/// The study (tests/benchmarks/pilot_screen_study.sh runs it; not in CI): 0, 150, 300 ms one
/// way, with the camera's bandwidth not binding (4000 kbps) and binding (CONAV_BINDING_KBPS,
/// default 250: about 7 of the camera's 15 frames a second), CONAV_STUDY_SECONDS each.
TEST(PilotScreenTest, DISABLED_Study) {
  const char* seconds = std::getenv("CONAV_STUDY_SECONDS");
  const char* binding = std::getenv("CONAV_BINDING_KBPS");
  for (const int kbps : {4000, binding ? std::atoi(binding) : 250}) {
    for (const int delay : {0, 150, 300}) {
      ScreenCase c;
      c.delay_ms = delay;
      c.camera_max_kbps = kbps;
      c.seconds = seconds ? std::atoi(seconds) : 20;
      const ScreenRun r = run_screen(c, "study");
      expect_frames_painted(r);
      print_row(c, r);
      std::fflush(stdout);
    }
  }
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? -1.0 : v[v.size() / 2];
}

/// What the camera costs the force loop (tests/benchmarks/pilot_screen_study.sh runs it; not
/// in CI): the pilot's and the robot's round trips without any camera and with the camera
/// on (15 frames a second rendered, streamed to the server and read back by the station's
/// screen), CONAV_COST_ROUNDS (default 10) alternating pairs of CONAV_STUDY_SECONDS each.
TEST(PilotScreenTest, DISABLED_CameraCost) {
  const char* rounds_env = std::getenv("CONAV_COST_ROUNDS");
  const char* seconds = std::getenv("CONAV_STUDY_SECONDS");
  const int rounds = rounds_env ? std::atoi(rounds_env) : 10;
  std::vector<double> pilot_off, pilot_on, robot_off, robot_on;
  for (int i = 0; i < rounds; ++i) {
    for (const bool camera : {false, true}) {
      ScreenCase c;
      c.camera = camera;
      c.browser = false;
      c.seconds = seconds ? std::atoi(seconds) : 20;
      const ScreenRun r = run_screen(c, "cost");
      std::printf(
          "camera cost: round %d, camera %s: pilot round trip p50 %.2f ms, p99 %.2f ms; "
          "robot odometry -> drive p50 %.2f ms, p99 %.2f ms\n",
          i + 1, camera ? "on " : "off", r.round_trip_p50_ms, r.round_trip_p99_ms, r.robot_p50_ms,
          r.robot_p99_ms);
      std::fflush(stdout);
      (camera ? pilot_on : pilot_off).push_back(r.round_trip_p99_ms);
      (camera ? robot_on : robot_off).push_back(r.robot_p99_ms);
    }
  }
  const auto spread = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    char out[48];
    std::snprintf(out, sizeof out, "%.2f-%.2f", v.front(), v.back());
    return std::string(out);
  };
  std::printf("camera cost: pilot p99 median %.2f ms off (%s), %.2f ms on (%s): ratio %.2f\n",
              median(pilot_off), spread(pilot_off).c_str(), median(pilot_on),
              spread(pilot_on).c_str(), median(pilot_on) / median(pilot_off));
  std::printf("camera cost: robot p99 median %.2f ms off (%s), %.2f ms on (%s): ratio %.2f\n",
              median(robot_off), spread(robot_off).c_str(), median(robot_on),
              spread(robot_on).c_str(), median(robot_on) / median(robot_off));
}

}  // namespace
}  // namespace conav::testing
