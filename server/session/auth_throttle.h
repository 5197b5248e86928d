#pragma once

#include <chrono>
#include <cstddef>
#include <map>
#include <mutex>
#include <string>
#include <vector>

namespace conav::session {

/// Slows a client that keeps failing to authenticate, on every door the server has (gRPC
/// calls, the operator page's Bearer keys and its WebSocket credentials share one).
///
/// Each failure adds one to the client's count, and the count leaks away at kFreeFailures per
/// kWindow (one every 12 s): a client that fails at most kFreeFailures times in a minute is
/// answered at once; each failure past that waits twice as long as the last, from kFirstDelay
/// up to kMaxDelay. A success forgets nothing: a client holding one valid credential (its own
/// key or session token) guesses at others no faster than one holding none. A count that has
/// leaked to zero is dropped; at most kMaxClients are tracked (the stalest dropped first).
/// Time is the caller's (`now`), so tests drive it. Thread-safe.
class AuthThrottle {
 public:
  using Clock = std::chrono::steady_clock;
  static constexpr int kFreeFailures = 5;
  static constexpr std::chrono::milliseconds kFirstDelay{100};
  static constexpr std::chrono::milliseconds kMaxDelay{5000};
  static constexpr std::chrono::seconds kWindow{60};
  static constexpr std::size_t kMaxClients = 10'000;

  /// Records a failure from `client` at `now`; returns how long to wait before answering it.
  std::chrono::milliseconds on_failure(const std::string& client, Clock::time_point now);
  /// The client's count at `now`, leaked (0 for a client never seen or forgotten).
  double failures(const std::string& client, Clock::time_point now) const;
  std::size_t tracked() const;

 private:
  struct Record {
    double failures = 0.0;  ///< As of `last`.
    Clock::time_point last;
  };
  static double leaked(const Record& r, Clock::time_point now);
  void make_room(Clock::time_point now);

  mutable std::mutex mutex_;
  std::map<std::string, Record> clients_;
};

/// The host of a gRPC peer string, without its port ("ipv4:10.0.0.7:5123" -> "10.0.0.7",
/// "ipv6:[::1]:5" -> "::1").
std::string peer_host(const std::string& grpc_peer);

/// The client a request comes from, for the throttle: `host` itself, or, when `host` is one
/// of `trusted_proxies`, the last address of its x-forwarded-for (the client the proxy saw).
std::string client_of(const std::string& host, const std::string& forwarded_for,
                      const std::vector<std::string>& trusted_proxies);

/// client_of(peer_host(grpc_peer), ...).
std::string client_address(const std::string& grpc_peer, const std::string& forwarded_for,
                           const std::vector<std::string>& trusted_proxies);

}  // namespace conav::session
