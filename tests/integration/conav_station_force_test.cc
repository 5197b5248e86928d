// The force a pilot feels, read where the station hands it to its device: conav-station over
// UDP, this test the device (stylus samples in, force datagrams out).
#include <signal.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <thread>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "devices/udp/udp_haptic_link.h"
#include "tests/integration/process.h"

namespace conav::testing {
namespace {

using nlohmann::json;
namespace udp = devices::udp;

const std::string kServer = CONAV_SERVER_PATH;
const std::string kCtl = CONAV_CTL_PATH;
const std::string kStation = CONAV_STATION_PATH;

struct Felt {
  double max_abs_x_n = 0.0, max_abs_y_n = 0.0;
  int forces = 0;
};

/// A server whose guidance.max_force_n is `max_force_n` (its default when 0), a session on
/// it, and a station whose device allows 10 N; the stylus held far forward and to the left
/// for 3 s. What the station told the device.
Felt felt_with(double max_force_n) {
  const std::string config = temp_path("server.yaml");
  {
    std::ofstream out(config);
    if (max_force_n > 0.0) out << "guidance:\n  max_force_n: " << max_force_n << "\n";
  }
  ChildProcess server({kServer, "--config", config, "--listen", "127.0.0.1:0", "--metrics-listen",
                       "off", "--store", test_store()});
  const std::string address = start_server(server);
  const ProcessResult made = run_process(kCtl + " --server " + address + " --json create-session");
  EXPECT_EQ(made.exit_code, 0) << made.err;
  const json j = json::parse(made.out);
  ChildProcess station({kStation, "--server", address, "--session", j["session_id"], "--token",
                        j["token"], "--device", "udp", "--udp-listen", "127.0.0.1:0",
                        "--max-device-force-n", "10"});
  unsigned port = 0;
  const std::string announce = station.read_line(5000);
  EXPECT_EQ(std::sscanf(announce.c_str(), "conav-station: udp listening on %u", &port), 1)
      << announce;
  udp::Endpoint device("127.0.0.1:0", "127.0.0.1:" + std::to_string(port), udp::Kind::kForce,
                       200'000'000);
  Felt felt;
  auto last = std::chrono::steady_clock::now();
  // 3 s of samples at 200 Hz, bounded in count: the stylus 8 cm forward (past the speed
  // limit) and 3 cm left. The station answers every sample with a force; all are read.
  auto next = std::chrono::steady_clock::now();
  for (int i = 0; i < 600; ++i) {
    next += std::chrono::milliseconds(5);
    device.send(udp::Kind::kStylus, Eigen::Vector3d(0.08, 0.03, 0.0), false);
    for (auto now = std::chrono::steady_clock::now(); now < next;
         now = std::chrono::steady_clock::now()) {
      const auto f = device.wait_newer(
          last, std::chrono::duration_cast<std::chrono::milliseconds>(next - now) +
                    std::chrono::milliseconds(1));
      if (!f) break;
      last = f->second;
      ++felt.forces;
      felt.max_abs_x_n = std::max(felt.max_abs_x_n, std::abs(f->first.payload.x()));
      felt.max_abs_y_n = std::max(felt.max_abs_y_n, std::abs(f->first.payload.y()));
    }
  }
  station.signal(SIGTERM);
  EXPECT_EQ(station.wait(5000), 0);
  server.signal(SIGTERM);
  EXPECT_EQ(server.wait(5000), 0);
  std::fprintf(stderr, "max_force_n %.1f: %d forces, max |Fx| %.3f N, max |Fy| %.3f N\n",
               max_force_n, felt.forces, felt.max_abs_x_n, felt.max_abs_y_n);
  return felt;
}

// Breaking it looks like: |Fx| past 2 N with max_force_n: 2 (the station bounding with a
// constant of its own, 25 N, whatever the server says), or no force at all.
TEST(StationForceTest, TheServersMaxForceBoundsTheForceTheStationCommandsToItsDevice) {
  const Felt bounded = felt_with(2.0);
  ASSERT_GT(bounded.forces, 50);
  EXPECT_LE(bounded.max_abs_x_n, 2.0 + 1e-9);
  EXPECT_LE(bounded.max_abs_y_n, 2.0 + 1e-9);
  EXPECT_GT(std::max(bounded.max_abs_x_n, bounded.max_abs_y_n), 1.99) << "the bound was reached";
  // The control: the same hand on a server with its default bound (25 N) feels more.
  const Felt free = felt_with(0.0);
  ASSERT_GT(free.forces, 50);
  EXPECT_GT(std::max(free.max_abs_x_n, free.max_abs_y_n), 2.5);
}

}  // namespace
}  // namespace conav::testing
