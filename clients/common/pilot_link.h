#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <mutex>
#include <optional>

#include "clients/common/client_logic.h"
#include "conav/v1/conav.pb.h"
#include "server/core/common/windowed_min.h"
#include "server/core/guidance/setpoint_force.h"

namespace conav::clients {

/// A steady-clock time as the seconds a station stamps its commands with.
double steady_seconds(Clock::time_point t);
Clock::time_point steady_time(double seconds);

/// The offset of a server's clock from ours, from round trips as NTP estimates it: a command
/// sent at t1 (our clock), stepped at s (the server's) and answered at t2 (ours) gives
/// offset = s - (t1 + t2) / 2, wrong by at most half the asymmetry of the two ways. The
/// estimate kept is the one of the fastest round trip of the last 10-20 s, the one with the
/// least queueing in it.
class ClockOffset {
 public:
  void add(double sent_s, double server_s, double received_s);
  /// Server clock minus ours (s); nothing before the first round trip.
  std::optional<double> offset_s() const { return best_.best(); }

 private:
  WindowedMin<double> best_{10.0};
};

/// The station's side of a pipelined pilot stream, shared by its three loops (sender, reply
/// reader, force renderer; thread-safe): the commands in flight (sent, not yet answered),
/// each reply matched to its command by seq with its round trip, and the latest set-point with
/// the time, on our clock, of the robot state behind it. Commands are never queued here: a
/// sender that finds max_in_flight unanswered skips its tick, and the next tick sends a newer
/// command (latest wins).
class PilotLink {
 public:
  explicit PilotLink(std::size_t max_in_flight) : max_in_flight_(max_in_flight) {
    current_.setpoint.no_force = true;  // Nothing to render before the first reply.
  }

  /// False while max_in_flight commands are unanswered.
  bool may_send() const;
  void on_sent(std::uint64_t seq, double sent_s);
  /// The round trip of the command `reply` answers (s); nothing, and the reply ignored, when
  /// it answers no command in flight. Commands in flight before it that it skipped are
  /// forgotten (a server answers each command in order, so they never will be).
  std::optional<double> on_reply(const v1::GuidanceReply& reply, double received_s);
  /// A new stream: what was in flight on the old one will never be answered. The set-point is
  /// kept: it ages, and fades, as any other.
  void new_stream();

  struct Current {
    guidance::ForceSetpoint setpoint;  ///< no_force before any reply.
    /// When (our clock, s) the robot state behind the set-point was measured: the server's
    /// step time in our clock, less the robot state's age then. Nothing before any reply.
    std::optional<double> born_s;
  };
  Current current() const;
  std::size_t in_flight() const;
  std::optional<double> clock_offset_s() const;
  /// The round trip, smoothed (an exponential average, a tenth per reply); 0 before any.
  double round_trip_s() const;

 private:
  const std::size_t max_in_flight_;
  mutable std::mutex mutex_;
  std::deque<std::pair<std::uint64_t, double>> in_flight_;  ///< (seq, sent), oldest first.
  ClockOffset offset_;
  Current current_;
  double round_trip_s_ = 0.0;
};

}  // namespace conav::clients
