// conav-station: maps the stylus to u_ref (forward/back -> v, left/right -> omega) and streams
// pilot commands at its own rate, pipelined (PilotStream: replies are matched by seq, never
// waited for); renders the force itself on every device sample, F = k_f (u_cbf - u_ref(now))
// from the latest set-point the server sent (ForceRenderer), so the spring's stiffness has no
// network delay and only its set-point is as old as the link; fades the force to zero when
// that set-point is older than --max-setpoint-age-ms.
#include <csignal>
#include <cstdio>
#include <thread>

#include "clients/common/command_line.h"
#include "clients/common/session_stream_loop.h"
#include "clients/station/force_renderer.h"
#include "clients/station/pilot_stream.h"
#include "clients/station/station_device.h"
#include "clients/station/station_options.h"
#include "clients/station/station_screen.h"
#include "clients/station/station_stats.h"

namespace {
std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop = true; }
}  // namespace

int main(int argc, char** argv) {
  using namespace conav::clients;
  CLI::App app{"conav-station: a haptic device's link to a conav-server session"};
  StationOptions o;
  add_station_flags(app, o);
  if (const auto code = parse_command_line(app, argc, argv, "conav-station")) return *code;
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  std::shared_ptr<grpc::Channel> channel;
  StationDevice d;
  PilotLink link(o.max_in_flight);
  StationStats stats;
  std::unique_ptr<StationScreen> screen;
  try {
    if (!o.screen_listen.empty()) screen = std::make_unique<StationScreen>(o, stats, link);
    channel = connect(o.connection);
    d = open_device(o.device);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "conav-station: error: %s\n", e.what());
    return 2;
  }
  if (screen) {
    screen->start(channel, g_stop);
    std::printf("conav-station: pilot's screen on %s\n", screen->url().c_str());
    std::fflush(stdout);
  }
  std::thread sim_thread;
  if (d.sim != nullptr) sim_thread = std::thread([&] { run_sim_device(*d.sim, o, g_stop); });
  ForceRenderer renderer({o.mapping, std::chrono::milliseconds(o.max_setpoint_age_ms),
                          std::chrono::milliseconds(o.ramp_ms)});
  std::thread render([&] { render_with_stats(*d.device, link, renderer, stats, g_stop); });
  // The device link's refusals, every 10 s while there are any.
  std::thread reporter([&] {
    for (auto next = Clock::now() + std::chrono::seconds(10); !g_stop;) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      if (Clock::now() < next) continue;
      next += std::chrono::seconds(10);
      if (d.refused() > 0) d.report_refused();
    }
  });
  PilotStream stream(o, *d.device, link, stats, g_stop);
  const auto open = [](conav::v1::CoNav::Stub& stub, grpc::ClientContext& ctx) {
    return stub.Pilot(&ctx);
  };
  const grpc::Status refused = run_session_stream(channel, {o.session, o.token}, g_stop,
                                                  "conav-station", open, std::ref(stream));
  g_stop = true;
  render.join();
  reporter.join();
  if (sim_thread.joinable()) sim_thread.join();
  screen.reset();
  stats.print();
  d.report_refused();
  return refused.ok() ? 0 : 2;
}
