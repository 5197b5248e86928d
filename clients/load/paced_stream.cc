#include "clients/load/paced_stream.h"

#include <cmath>
#include <mutex>
#include <thread>

namespace conav::load {

using Clock = std::chrono::steady_clock;

StreamStats run_paced(Stream& stream, double rate_hz, std::chrono::duration<double> duration) {
  const auto period =
      std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / rate_hz));
  const auto count = static_cast<std::uint64_t>(std::floor(duration.count() * rate_hz));
  std::vector<Clock::time_point> sent_at(count);
  std::vector<double> rtt(count, -1.0);
  std::mutex mutex;  // sent_at[k] is written before command k goes out; the lock orders it.
  StreamStats stats;
  std::thread reader([&] {
    v1::GuidanceReply reply;
    while (stream.Read(&reply)) {
      const auto now = Clock::now();
      const std::uint64_t k = reply.seq();
      const std::lock_guard lock(mutex);
      if (k < count && rtt[k] < 0.0) {
        rtt[k] = std::chrono::duration<double, std::micro>(now - sent_at[k]).count();
        ++stats.received;
      }
    }
  });
  v1::PilotCommand command;
  command.mutable_velocity_mps()->set_x(0.3);
  command.mutable_velocity_mps()->set_y(0.05);
  const auto start = Clock::now() + period;
  for (std::uint64_t k = 0; k < count; ++k) {
    const auto due = start + k * period;
    std::this_thread::sleep_until(due);
    command.set_seq(k);
    const auto now = Clock::now();
    if (now - due > period) ++stats.late;
    {
      const std::lock_guard lock(mutex);
      sent_at[k] = now;
    }
    if (!stream.Write(command)) break;
    ++stats.sent;
  }
  stream.WritesDone();
  reader.join();
  for (double v : rtt) {
    if (v >= 0.0) stats.round_trip_us.push_back(v);
  }
  return stats;
}

}  // namespace conav::load
