#include "clients/common/percentiles.h"

#include <algorithm>
#include <cstdio>

namespace conav::clients {

Percentiles percentiles(std::vector<double> s) {
  Percentiles p;
  p.count = s.size();
  if (s.empty()) return p;
  std::sort(s.begin(), s.end());
  const auto at = [&](double q) {
    return s[std::min(s.size() - 1, static_cast<std::size_t>(q * static_cast<double>(s.size())))];
  };
  p.p50 = at(0.50);
  p.p99 = at(0.99);
  p.p999 = at(0.999);
  p.max = s.back();
  return p;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::string latency_summary(std::vector<double> samples_us) {
  if (samples_us.empty()) return "no samples";
  const Percentiles p = percentiles(std::move(samples_us));
  char out[96];
  std::snprintf(out, sizeof(out), "p50 %.0f us, p99 %.0f us (%zu samples)", p.p50, p.p99, p.count);
  return out;
}

void SampleReservoir::add(double sample) {
  ++seen_;
  if (kept_.size() < capacity_) {
    kept_.push_back(sample);
    return;
  }
  const std::uint64_t j = std::uniform_int_distribution<std::uint64_t>(0, seen_ - 1)(rng_);
  if (j < capacity_) kept_[j] = sample;
}

std::string latency_summary(const SampleReservoir& samples_us) {
  if (samples_us.seen() == 0) return "no samples";
  const Percentiles p = percentiles(samples_us.kept());
  char out[96];
  std::snprintf(out, sizeof(out), "p50 %.0f us, p99 %.0f us (%llu samples)", p.p50, p.p99,
                static_cast<unsigned long long>(samples_us.seen()));
  return out;
}

}  // namespace conav::clients
