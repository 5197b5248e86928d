#pragma once

#include <cstdint>
#include <random>
#include <string>
#include <vector>

namespace conav::clients {

/// Order statistics of latency samples (any unit): the nearest-rank value at each quantile.
struct Percentiles {
  double p50 = 0, p99 = 0, p999 = 0, max = 0;
  std::size_t count = 0;
};
Percentiles percentiles(std::vector<double> samples);

/// The median of `values` (the mean of the middle two for an even count); 0 when empty.
double median(std::vector<double> values);

/// "p50 X us, p99 Y us (N samples)" of latencies in microseconds; "no samples" when empty.
std::string latency_summary(std::vector<double> samples_us);

/// At most `capacity` samples kept of any number seen, each seen one equally likely to be
/// kept (Vitter's algorithm R, fixed seed): a station measuring every 1 kHz sample for a day
/// keeps a few MB, and its percentiles stay those of the whole run, not of its last minutes.
class SampleReservoir {
 public:
  explicit SampleReservoir(std::size_t capacity = 200'000) : capacity_(capacity) {}
  void add(double sample);
  std::uint64_t seen() const { return seen_; }
  const std::vector<double>& kept() const { return kept_; }

 private:
  std::size_t capacity_;
  std::uint64_t seen_ = 0;
  std::vector<double> kept_;
  std::mt19937_64 rng_{0x5eed};
};

/// As latency_summary, percentiles of what the reservoir kept; N is every sample seen.
std::string latency_summary(const SampleReservoir& samples_us);

}  // namespace conav::clients
