#include "clients/common/pilot_link.h"

#include "proto/convert/reply_wire.h"

namespace conav::clients {

double steady_seconds(Clock::time_point t) {
  return std::chrono::duration<double>(t.time_since_epoch()).count();
}

Clock::time_point steady_time(double seconds) {
  return Clock::time_point(
      std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds)));
}

void ClockOffset::add(double sent_s, double server_s, double received_s) {
  const double round_trip = received_s - sent_s;
  best_.add(received_s, server_s - 0.5 * (sent_s + received_s), round_trip);
}

bool PilotLink::may_send() const {
  const std::lock_guard lock(mutex_);
  return in_flight_.size() < max_in_flight_;
}

void PilotLink::on_sent(std::uint64_t seq, double sent_s) {
  const std::lock_guard lock(mutex_);
  in_flight_.emplace_back(seq, sent_s);
}

std::optional<double> PilotLink::on_reply(const v1::GuidanceReply& reply, double received_s) {
  const std::lock_guard lock(mutex_);
  while (!in_flight_.empty() && in_flight_.front().first < reply.seq()) in_flight_.pop_front();
  if (in_flight_.empty() || in_flight_.front().first != reply.seq()) return std::nullopt;
  const double sent_s = in_flight_.front().second;
  in_flight_.pop_front();
  offset_.add(sent_s, reply.server_stamp_s(), received_s);
  current_.setpoint = convert::setpoint(reply);
  // The server's step, on our clock, less how old the robot state behind it was.
  const double offset = *offset_.offset_s();
  current_.born_s = reply.server_stamp_s() - offset - reply.robot_state_age_s();
  const double round_trip = received_s - sent_s;
  round_trip_s_ = round_trip_s_ == 0.0 ? round_trip : 0.9 * round_trip_s_ + 0.1 * round_trip;
  return round_trip;
}

void PilotLink::new_stream() {
  const std::lock_guard lock(mutex_);
  in_flight_.clear();
}

PilotLink::Current PilotLink::current() const {
  const std::lock_guard lock(mutex_);
  return current_;
}

std::size_t PilotLink::in_flight() const {
  const std::lock_guard lock(mutex_);
  return in_flight_.size();
}

double PilotLink::round_trip_s() const {
  const std::lock_guard lock(mutex_);
  return round_trip_s_;
}

std::optional<double> PilotLink::clock_offset_s() const {
  const std::lock_guard lock(mutex_);
  return offset_.offset_s();
}

}  // namespace conav::clients
