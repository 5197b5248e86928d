#include "server/session/auth_throttle.h"

#include <algorithm>
#include <cmath>

namespace conav::session {

double AuthThrottle::leaked(const Record& r, Clock::time_point now) {
  const double elapsed_s = std::max(0.0, std::chrono::duration<double>(now - r.last).count());
  const double per_s =
      kFreeFailures / std::chrono::duration<double>(std::chrono::seconds(kWindow)).count();
  return std::max(0.0, r.failures - per_s * elapsed_s);
}

void AuthThrottle::make_room(Clock::time_point now) {
  std::erase_if(clients_, [&](const auto& kv) { return leaked(kv.second, now) <= 0.0; });
  if (clients_.size() < kMaxClients) return;
  const auto stalest = std::min_element(clients_.begin(), clients_.end(), [](auto& a, auto& b) {
    return a.second.last < b.second.last;
  });
  clients_.erase(stalest);
}

std::chrono::milliseconds AuthThrottle::on_failure(const std::string& client,
                                                   Clock::time_point now) {
  const std::lock_guard lock(mutex_);
  if (clients_.size() >= kMaxClients && !clients_.contains(client)) make_room(now);
  Record& r = clients_[client];
  r.failures = leaked(r, now) + 1.0;
  r.last = std::max(r.last, now);
  // A hair of slack so that exactly kFreeFailures at one instant stay free.
  const double over = r.failures - kFreeFailures - 1e-9;
  if (over <= 0.0) return std::chrono::milliseconds(0);
  const int doublings = std::min(static_cast<int>(std::ceil(over)) - 1, 16);
  return std::min(kMaxDelay, kFirstDelay * (1 << doublings));
}

double AuthThrottle::failures(const std::string& client, Clock::time_point now) const {
  const std::lock_guard lock(mutex_);
  const auto it = clients_.find(client);
  return it == clients_.end() ? 0.0 : leaked(it->second, now);
}

std::size_t AuthThrottle::tracked() const {
  const std::lock_guard lock(mutex_);
  return clients_.size();
}

std::string peer_host(const std::string& grpc_peer) {
  // "ipv4:1.2.3.4:5", "ipv6:[::1]:5", "unix:/path".
  std::string host = grpc_peer;
  if (const auto colon = host.find(':'); colon != std::string::npos) host = host.substr(colon + 1);
  if (!host.empty() && host.front() == '[') {
    host = host.substr(1, host.find(']') - 1);
  } else if (const auto colon = host.rfind(':'); colon != std::string::npos) {
    host = host.substr(0, colon);
  }
  return host;
}

std::string client_of(const std::string& host, const std::string& forwarded_for,
                      const std::vector<std::string>& trusted_proxies) {
  if (forwarded_for.empty() ||
      std::find(trusted_proxies.begin(), trusted_proxies.end(), host) == trusted_proxies.end()) {
    return host;
  }
  std::string last = forwarded_for.substr(forwarded_for.rfind(',') + 1);
  last.erase(0, last.find_first_not_of(' '));
  last.erase(last.find_last_not_of(' ') + 1);
  return last.empty() ? host : last;
}

std::string client_address(const std::string& grpc_peer, const std::string& forwarded_for,
                           const std::vector<std::string>& trusted_proxies) {
  return client_of(peer_host(grpc_peer), forwarded_for, trusted_proxies);
}

}  // namespace conav::session
