#pragma once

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

}  // namespace conav::clients
