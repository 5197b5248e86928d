#include "clients/load/load_rounds.h"

#include <cstdio>
#include <iostream>
#include <optional>
#include <stdexcept>
#include <thread>

#include <nlohmann/json.hpp>

#include "clients/load/echo_process.h"
#include "clients/load/paced_stream.h"
#include "conav/v1/conav.grpc.pb.h"
#include "conav/v1/echo.grpc.pb.h"
#include "proto/convert/geometry_wire.h"

namespace conav::load {
namespace {

using clients::Percentiles;

Round summarize(std::vector<StreamStats>& stats) {
  Round r;
  std::vector<double> rtt;
  for (StreamStats& s : stats) {
    r.sent += s.sent;
    r.received += s.received;
    r.late += s.late;
    rtt.insert(rtt.end(), s.round_trip_us.begin(), s.round_trip_us.end());
  }
  r.p = conav::clients::percentiles(std::move(rtt));
  return r;
}

v1::CreateSessionResponse create(v1::CoNav::Stub& stub, const std::string& api_key,
                                 std::uint32_t nodes, std::uint32_t seed) {
  v1::CreateSessionRequest req;
  req.set_map_id("default");
  *req.mutable_start() = conav::convert::to_proto(conav::geometry::Pose2{1.0, 5.0, 0.0});
  *req.mutable_goal() = conav::convert::to_proto(conav::geometry::Pose2{9.0, 5.0, 0.0});
  if (nodes) req.mutable_planner()->set_max_nodes(nodes);
  req.mutable_planner()->set_seed(seed);
  grpc::ClientContext ctx;
  conav::clients::add_api_key(ctx, api_key);
  v1::CreateSessionResponse resp;
  const grpc::Status s = stub.CreateSession(&ctx, req, &resp);
  if (!s.ok()) throw std::runtime_error(conav::clients::describe(s));
  return resp;
}

void wait_ready(v1::CoNav::Stub& stub, const v1::CreateSessionResponse& s) {
  for (;;) {
    grpc::ClientContext ctx;
    conav::clients::authorize(ctx, s.session_id(), s.watch_token());
    v1::GetSessionRequest req;
    v1::SessionInfo info;
    if (!stub.GetSession(&ctx, req, &info).ok()) throw std::runtime_error("session vanished");
    if (info.state() == v1::SESSION_STATE_FAILED) throw std::runtime_error(info.failure());
    if (info.state() != v1::SESSION_STATE_PLANNING) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

void close(v1::CoNav::Stub& stub, const v1::CreateSessionResponse& s) {
  grpc::ClientContext ctx;
  conav::clients::authorize(ctx, s.session_id(), s.token());
  v1::CloseSessionResponse resp;
  (void)stub.CloseSession(&ctx, {}, &resp);
}

/// One round against conav-server: fresh sessions (sharing one cached tree), one channel per
/// stream as separate stations would have; optionally a big tree planned meanwhile.
Round conav_round(const LoadSettings& s, v1::CoNav::Stub& stub, double* plan_wait_s) {
  std::vector<v1::CreateSessionResponse> made;
  for (std::size_t i = 0; i < s.sessions; ++i) {
    made.push_back(create(stub, s.connection.api_key, 0, 1));
  }
  for (const auto& m : made) wait_ready(stub, m);
  std::vector<StreamStats> stats(s.sessions);
  std::vector<std::thread> threads;
  std::thread planner;
  if (plan_wait_s != nullptr) {
    planner = std::thread([&] {
      const auto t0 = std::chrono::steady_clock::now();
      const auto big = create(stub, s.connection.api_key, s.plan_nodes, 77);
      wait_ready(stub, big);
      *plan_wait_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      close(stub, big);
    });
  }
  for (std::size_t i = 0; i < s.sessions; ++i) {
    threads.emplace_back([&, i] {
      auto own = v1::CoNav::NewStub(conav::clients::connect(s.connection));
      grpc::ClientContext ctx;
      conav::clients::authorize(ctx, made[i].session_id(), made[i].token());
      auto stream = own->Pilot(&ctx);
      stats[i] =
          conav::load::run_paced(*stream, s.rate_hz, std::chrono::duration<double>(s.duration_s));
      stream->Finish();
    });
  }
  for (auto& t : threads) t.join();
  if (planner.joinable()) planner.join();
  for (const auto& m : made) close(stub, m);
  return summarize(stats);
}

/// The same load against the echo process.
Round echo_round(const LoadSettings& s, const std::string& address) {
  std::vector<StreamStats> stats(s.sessions);
  std::vector<std::thread> threads;
  for (std::size_t i = 0; i < s.sessions; ++i) {
    threads.emplace_back([&, i] {
      auto e = v1::Echo::NewStub(conav::clients::connect(address));
      grpc::ClientContext ctx;
      auto stream = e->Echo(&ctx);
      stats[i] =
          conav::load::run_paced(*stream, s.rate_hz, std::chrono::duration<double>(s.duration_s));
      stream->Finish();
    });
  }
  for (auto& t : threads) t.join();
  return summarize(stats);
}

template <class F>
double median_of(const std::vector<Round>& rounds, F f) {
  std::vector<double> v;
  for (const Round& r : rounds) v.push_back(static_cast<double>(f(r)));
  return conav::clients::median(std::move(v));
}

template <class F>
nlohmann::json each(const std::vector<Round>& rounds, F f) {
  nlohmann::json a = nlohmann::json::array();
  for (const Round& r : rounds) a.push_back(f(r));
  return a;
}

}  // namespace

LoadRun run_rounds(const LoadSettings& s) {
  auto stub = v1::CoNav::NewStub(conav::clients::connect(s.connection));
  std::optional<conav::load::EchoProcess> own_echo;
  std::string echo_address = s.echo_server;
  if (!s.no_echo && echo_address.empty()) {
    own_echo.emplace();
    echo_address = own_echo->address();
  }
  LoadRun run;
  for (std::size_t k = 0; k < s.rounds; ++k) {  // A B A B ...: the same generator for both.
    run.server.push_back(
        conav_round(s, *stub, k == 0 && s.plan_nodes > 0 ? &run.plan_wait_s : nullptr));
    if (!s.no_echo) run.echo.push_back(echo_round(s, echo_address));
  }
  return run;
}

int report(const LoadSettings& s, const LoadRun& run) {
  const std::vector<Round>& conav = run.server;
  const std::vector<Round>& echo = run.echo;
  const double plan_wait_s = run.plan_wait_s;
  const auto p50 = [](const Round& r) { return r.p.p50; };
  const auto p99 = [](const Round& r) { return r.p.p99; };
  const double conav_p99 = median_of(conav, p99);
  const double echo_p99 = echo.empty() ? 0.0 : median_of(echo, p99);
  const double ratio = echo_p99 > 0.0 ? conav_p99 / echo_p99 : 0.0;
  std::uint64_t sent = 0, received = 0;
  for (const Round& r : conav) {
    sent += r.sent;
    received += r.received;
  }
  if (s.json) {
    nlohmann::json j{{"sessions", s.sessions},
                     {"rate_hz", s.rate_hz},
                     {"duration_s", s.duration_s},
                     {"rounds", s.rounds},
                     {"sent", median_of(conav, [](const Round& r) { return r.sent; })},
                     {"received", median_of(conav, [](const Round& r) { return r.received; })},
                     {"late", median_of(conav, [](const Round& r) { return r.late; })},
                     {"p50_us", median_of(conav, p50)},
                     {"p99_us", conav_p99},
                     {"p999_us", median_of(conav, [](const Round& r) { return r.p.p999; })},
                     {"max_us", median_of(conav, [](const Round& r) { return r.p.max; })},
                     {"round_p50_us", each(conav, p50)},
                     {"round_p99_us", each(conav, p99)},
                     {"total_sent", sent},
                     {"total_received", received}};
    if (!s.no_echo) {
      j["echo_p50_us"] = median_of(echo, p50);
      j["echo_p99_us"] = echo_p99;
      j["echo_sent"] = median_of(echo, [](const Round& r) { return r.sent; });
      j["echo_received"] = median_of(echo, [](const Round& r) { return r.received; });
      j["round_echo_p50_us"] = each(echo, p50);
      j["round_echo_p99_us"] = each(echo, p99);
      j["p99_ratio"] = ratio;
    }
    if (s.plan_nodes > 0) j["plan_wait_s"] = plan_wait_s;
    std::cout << j.dump() << '\n';
  } else {
    std::printf("conav-load: %zu stream(s) at %.0f Hz for %.1f s, %zu round(s)\n", s.sessions,
                s.rate_hz, s.duration_s, s.rounds);
    for (std::size_t k = 0; k < s.rounds; ++k) {
      const Round& c = conav[k];
      std::printf(
          "  round %zu server: sent %llu, received %llu, late %llu; p50 %.0f us, p99 %.0f us",
          k + 1, static_cast<unsigned long long>(c.sent),
          static_cast<unsigned long long>(c.received), static_cast<unsigned long long>(c.late),
          c.p.p50, c.p.p99);
      if (!echo.empty())
        std::printf("; echo p50 %.0f us, p99 %.0f us", echo[k].p.p50, echo[k].p.p99);
      std::printf("\n");
    }
    std::printf("  median over rounds: server p50 %.0f us, p99 %.0f us", median_of(conav, p50),
                conav_p99);
    if (!echo.empty()) {
      std::printf("; echo p50 %.0f us, p99 %.0f us; server/echo p99 ratio %.2f",
                  median_of(echo, p50), echo_p99, ratio);
    }
    std::printf("\n");
    if (s.plan_nodes > 0)
      std::printf("  a %u-node tree was planned meanwhile in %.2f s\n", s.plan_nodes, plan_wait_s);
  }
  return received == sent ? 0 : 1;
}

}  // namespace conav::load
