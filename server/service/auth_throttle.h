#pragma once

#include <chrono>
#include <cstddef>
#include <map>
#include <mutex>
#include <string>
#include <vector>

namespace conav::service {

/// Slows a client that keeps failing to authenticate. The first kFreeFailures failures within
/// kWindow are answered at once; each one after waits twice as long as the last, from
/// kFirstDelay up to kMaxDelay. A success from the client clears its record, and a record
/// untouched for kWindow is forgotten; at most kMaxClients are tracked (the stalest dropped).
/// Thread-safe.
class AuthThrottle {
 public:
  using Clock = std::chrono::steady_clock;
  static constexpr int kFreeFailures = 5;
  static constexpr std::chrono::milliseconds kFirstDelay{100};
  static constexpr std::chrono::milliseconds kMaxDelay{5000};
  static constexpr std::chrono::seconds kWindow{60};
  static constexpr std::size_t kMaxClients = 10'000;

  /// Records a failure from `client`; returns how long to wait before answering it.
  std::chrono::milliseconds on_failure(const std::string& client, Clock::time_point now);
  void on_success(const std::string& client);

 private:
  struct Record {
    int failures = 0;
    Clock::time_point last;
  };
  std::mutex mutex_;
  std::map<std::string, Record> clients_;
};

/// The client a call comes from, for the throttle: the peer's address without its port
/// ("ipv4:10.0.0.7:5123" -> "10.0.0.7"); when that peer is one of `trusted_proxies`, the
/// last address of its x-forwarded-for instead (the client the proxy saw).
std::string client_address(const std::string& peer, const std::string& forwarded_for,
                           const std::vector<std::string>& trusted_proxies);

}  // namespace conav::service
