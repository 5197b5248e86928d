// conav-load: N sessions streaming paced pilot commands; each reply's round trip, against a
// bare gRPC echo of the same messages measured in the same run.
#include <cstdio>
#include <iostream>
#include <thread>

#include <CLI/CLI.hpp>

#include <nlohmann/json.hpp>
#include "clients/common/command_line.h"

#include "clients/common/connection.h"
#include "clients/load/echo_server.h"
#include "clients/load/paced_stream.h"
#include "conav/v1/conav.grpc.pb.h"
#include "conav/v1/echo.grpc.pb.h"

namespace {

namespace v1 = conav::v1;
using conav::load::StreamStats;

struct Totals {
  std::uint64_t sent = 0, received = 0, late = 0;
  std::vector<double> rtt;
  void add(StreamStats& s) {
    sent += s.sent;
    received += s.received;
    late += s.late;
    rtt.insert(rtt.end(), s.round_trip_us.begin(), s.round_trip_us.end());
  }
};

v1::CreateSessionResponse create(v1::CoNav::Stub& stub, std::uint32_t nodes, std::uint32_t seed) {
  v1::CreateSessionRequest req;
  req.set_map_id("default");
  req.mutable_start()->set_x_m(1.0);
  req.mutable_start()->set_y_m(5.0);
  req.mutable_goal()->set_x_m(9.0);
  req.mutable_goal()->set_y_m(5.0);
  if (nodes) req.mutable_planner()->set_max_nodes(nodes);
  req.mutable_planner()->set_seed(seed);
  grpc::ClientContext ctx;
  v1::CreateSessionResponse resp;
  const grpc::Status s = stub.CreateSession(&ctx, req, &resp);
  if (!s.ok()) throw std::runtime_error(conav::clients::describe(s));
  return resp;
}

bool ready(v1::CoNav::Stub& stub, const std::string& id) {
  grpc::ClientContext ctx;
  v1::GetSessionRequest req;
  req.set_session_id(id);
  v1::SessionInfo info;
  if (!stub.GetSession(&ctx, req, &info).ok()) throw std::runtime_error("session vanished");
  if (info.state() == v1::SESSION_STATE_FAILED) throw std::runtime_error(info.failure());
  return info.state() != v1::SESSION_STATE_PLANNING;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"conav-load: pilot-stream round trips under load, against a bare echo"};
  std::string server = "127.0.0.1:50051";
  std::size_t sessions = 1;
  double rate_hz = 1000.0, duration_s = 5.0;
  std::uint32_t plan_nodes = 0;
  bool json = false;
  app.add_option("--server", server, "conav-server address")->capture_default_str();
  app.add_option("--sessions", sessions, "Streams at once")
      ->capture_default_str()
      ->check(CLI::Range(std::size_t{1}, std::size_t{256}));
  app.add_option("--rate-hz", rate_hz, "Commands per second per stream")
      ->capture_default_str()
      ->check(CLI::Range(1.0, 20000.0));
  app.add_option("--duration-s", duration_s, "Seconds of load per measurement")
      ->capture_default_str()
      ->check(CLI::Range(0.1, 3600.0));
  app.add_option("--plan-nodes", plan_nodes,
                 "Meanwhile, plan a tree of this many nodes for a new session (0: none)");
  app.add_flag("--json", json, "Print JSON");
  if (const auto code = conav::clients::parse_command_line(app, argc, argv, "conav-load")) {
    return *code;
  }

  try {
    const auto duration = std::chrono::duration<double>(duration_s);
    auto stub = v1::CoNav::NewStub(conav::clients::connect(server));
    std::vector<v1::CreateSessionResponse> made;
    for (std::size_t i = 0; i < sessions; ++i) made.push_back(create(*stub, 0, 1));
    for (const auto& m : made) {
      while (!ready(*stub, m.session_id()))
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }

    // Against the server: one channel per stream, as separate stations would have.
    std::vector<StreamStats> stats(sessions);
    std::vector<std::thread> threads;
    double plan_wait_s = -1.0;
    std::thread planner;
    if (plan_nodes > 0) {
      planner = std::thread([&] {
        const auto t0 = std::chrono::steady_clock::now();
        const auto s = create(*stub, plan_nodes, 77);
        while (!ready(*stub, s.session_id()))
          std::this_thread::sleep_for(std::chrono::milliseconds(10));
        plan_wait_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      });
    }
    for (std::size_t i = 0; i < sessions; ++i) {
      threads.emplace_back([&, i] {
        auto own = v1::CoNav::NewStub(conav::clients::connect(server));
        grpc::ClientContext ctx;
        conav::clients::authorize(ctx, made[i].session_id(), made[i].token());
        auto stream = own->Pilot(&ctx);
        stats[i] = conav::load::run_paced(*stream, rate_hz, duration);
        stream->Finish();
      });
    }
    for (auto& t : threads) t.join();
    if (planner.joinable()) planner.join();
    threads.clear();

    // The same load against a bare echo in this process.
    conav::load::EchoServer echo;
    std::vector<StreamStats> echo_stats(sessions);
    for (std::size_t i = 0; i < sessions; ++i) {
      threads.emplace_back([&, i] {
        auto e = v1::Echo::NewStub(conav::clients::connect(echo.address()));
        grpc::ClientContext ctx;
        auto stream = e->Echo(&ctx);
        echo_stats[i] = conav::load::run_paced(*stream, rate_hz, duration);
        stream->Finish();
      });
    }
    for (auto& t : threads) t.join();

    Totals total, echo_total;
    for (auto& s : stats) total.add(s);
    for (auto& s : echo_stats) echo_total.add(s);
    const auto p = conav::load::percentiles(total.rtt);
    const auto e = conav::load::percentiles(echo_total.rtt);
    const double ratio = e.p99 > 0.0 ? p.p99 / e.p99 : 0.0;
    if (json) {
      nlohmann::json j{{"sessions", sessions},
                       {"rate_hz", rate_hz},
                       {"duration_s", duration_s},
                       {"sent", total.sent},
                       {"received", total.received},
                       {"late", total.late},
                       {"p50_us", p.p50},
                       {"p99_us", p.p99},
                       {"p999_us", p.p999},
                       {"max_us", p.max},
                       {"echo_p50_us", e.p50},
                       {"echo_p99_us", e.p99},
                       {"echo_sent", echo_total.sent},
                       {"echo_received", echo_total.received},
                       {"p99_ratio", ratio}};
      if (plan_nodes > 0) j["plan_wait_s"] = plan_wait_s;
      std::cout << j.dump() << '\n';
    } else {
      std::printf("conav-load: %zu stream(s) at %.0f Hz for %.1f s\n", sessions, rate_hz,
                  duration_s);
      std::printf(
          "  server: sent %llu, received %llu, late %llu; round trip p50 %.0f us, p99 %.0f "
          "us, p99.9 %.0f us, max %.0f us\n",
          static_cast<unsigned long long>(total.sent),
          static_cast<unsigned long long>(total.received),
          static_cast<unsigned long long>(total.late), p.p50, p.p99, p.p999, p.max);
      std::printf("  echo:   p50 %.0f us, p99 %.0f us; server/echo p99 ratio %.2f\n", e.p50, e.p99,
                  ratio);
      if (plan_nodes > 0)
        std::printf("  a %u-node tree was planned meanwhile in %.2f s\n", plan_nodes, plan_wait_s);
    }
    return total.received == total.sent ? 0 : 1;
  } catch (const std::exception& ex) {
    std::fprintf(stderr, "conav-load: error: %s\n", ex.what());
    return 2;
  }
}
