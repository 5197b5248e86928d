#include "server/service/auth_throttle.h"

#include <algorithm>
#include <vector>

namespace conav::service {

std::chrono::milliseconds AuthThrottle::on_failure(const std::string& client,
                                                   Clock::time_point now) {
  const std::lock_guard lock(mutex_);
  if (clients_.size() >= kMaxClients && !clients_.contains(client)) {
    auto stalest = clients_.begin();
    for (auto it = clients_.begin(); it != clients_.end(); ++it) {
      if (it->second.last < stalest->second.last) stalest = it;
    }
    clients_.erase(stalest);
  }
  Record& r = clients_[client];
  if (r.failures > 0 && now - r.last > kWindow) r.failures = 0;
  r.last = now;
  ++r.failures;
  if (r.failures <= kFreeFailures) return std::chrono::milliseconds(0);
  const int doublings = std::min(r.failures - kFreeFailures - 1, 16);
  return std::min(kMaxDelay, kFirstDelay * (1 << doublings));
}

void AuthThrottle::on_success(const std::string& client) {
  const std::lock_guard lock(mutex_);
  clients_.erase(client);
}

std::string client_address(const std::string& peer, const std::string& forwarded_for,
                           const std::vector<std::string>& trusted_proxies) {
  // "ipv4:1.2.3.4:5", "ipv6:[::1]:5", "unix:/path".
  std::string host = peer;
  if (const auto colon = host.find(':'); colon != std::string::npos) host = host.substr(colon + 1);
  if (!host.empty() && host.front() == '[') {
    host = host.substr(1, host.find(']') - 1);
  } else if (const auto colon = host.rfind(':'); colon != std::string::npos) {
    host = host.substr(0, colon);
  }
  if (forwarded_for.empty() ||
      std::find(trusted_proxies.begin(), trusted_proxies.end(), host) == trusted_proxies.end()) {
    return host;
  }
  std::string last = forwarded_for.substr(forwarded_for.rfind(',') + 1);
  last.erase(0, last.find_first_not_of(' '));
  last.erase(last.find_last_not_of(' ') + 1);
  return last.empty() ? host : last;
}

}  // namespace conav::service
