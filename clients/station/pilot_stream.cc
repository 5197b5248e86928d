#include "clients/station/pilot_stream.h"

#include <cstdio>
#include <thread>

#include "proto/convert/wire_limits.h"
#include "server/core/stylus/stylus_hand.h"

namespace conav::clients {

bool PilotStream::operator()(Stream& stream, grpc::ClientContext& ctx) {
  link_.new_stream();
  std::atomic<bool> broken{false}, streamed{false};
  std::thread reader([&] {
    v1::GuidanceReply reply;
    while (stream.Read(&reply)) {
      const auto received = Clock::now();
      streamed = true;
      const auto round_trip = link_.on_reply(reply, steady_seconds(received));
      {
        const std::lock_guard lock(stats_.mutex);
        ++stats_.replies;
        stats_.last_reply = received;
        if (reply.late()) ++stats_.late;
        stats_.at_goal = reply.at_goal();
        stats_.planning = reply.planning();
        stats_.robot_lost = reply.robot_lost();
        if (round_trip) stats_.round_trip_us.add(1e6 * *round_trip);
      }
      if (reply.at_goal() && o_.exit_at_goal && !stop_.exchange(true)) {
        std::printf("conav-station: at goal\n");
        std::fflush(stdout);
      }
    }
    broken = true;
  });
  // A Write held up by a backed-up link must not keep a stopping station waiting. Only when
  // stopping: a stream that ended by itself keeps the server's status (a cancel would turn
  // NOT_FOUND into CANCELLED).
  std::thread canceller([&] {
    while (!stop_ && !broken) std::this_thread::sleep_for(std::chrono::milliseconds(20));
    if (stop_) ctx.TryCancel();
  });
  const auto period = std::chrono::microseconds(1'000'000 / o_.rate_hz);
  auto next = Clock::now();
  while (!stop_ && !broken) {
    next += period;
    std::this_thread::sleep_until(next);
    // After a Write that blocked, send the newest command once, never a catch-up burst.
    if (Clock::now() - next > period) next = Clock::now();
    if (!link_.may_send()) {
      const std::lock_guard lock(stats_.mutex);
      ++stats_.held_back;
      continue;
    }
    const auto sample = device_.latest_sample();
    // No sample yet (a UDP device not heard from): a centred stylus, i.e. u_ref = 0.
    const auto c = o_.mapping.to_command(sample ? sample->position_m : Eigen::Vector3d::Zero());
    v1::PilotCommand cmd;
    cmd.set_seq(++seq_);
    const auto sent = Clock::now();
    cmd.set_stamp_s(steady_seconds(sent));
    cmd.set_speed_mps(c.speed_mps);
    cmd.set_yaw_rate_radps(c.yaw_rate_radps);
    // Ask for the set-point of where the robot will be when the pilot's answer lands.
    if (o_.predict) cmd.set_predict_s(std::min(link_.round_trip_s(), convert::kMaxPredictS));
    link_.on_sent(cmd.seq(), cmd.stamp_s());
    if (!stream.Write(cmd)) break;
    const std::lock_guard lock(stats_.mutex);
    ++stats_.sent;
    if (!stats_.first_sent) stats_.first_sent = sent;
  }
  broken = true;
  canceller.join();
  reader.join();
  return streamed;
}

void run_sim_device(devices::SimHapticDevice& sim, const StationOptions& o,
                    const std::atomic<bool>& stop) {
  const auto period = std::chrono::microseconds(1'000'000 / o.device_hz);
  const auto start = Clock::now();
  auto next = start;
  int phase = 0;  // 0 before the disagreement, 1 during, 2 after.
  while (!stop) {
    next += period;
    std::this_thread::sleep_until(next);
    const double t = std::chrono::duration<double>(Clock::now() - start).count();
    if (o.disagree_at_s > 0.0 && phase == 0 && t >= o.disagree_at_s) {
      // At the hand's usual pace, to one side: a pilot who wants to go round the other way.
      sim.steer(Eigen::Vector3d(stylus::StylusHand{}.engage_m, o.disagree_lateral_m, 0.0));
      phase = 1;
    } else if (phase == 1 && t >= o.disagree_at_s + o.disagree_for_s) {
      sim.yield_to_force();
      phase = 2;
    }
    sim.step(std::chrono::duration<double>(period).count(), Clock::now());
  }
}

}  // namespace conav::clients
