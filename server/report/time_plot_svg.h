#pragma once

#include <string>
#include <utility>
#include <vector>

namespace conav::report {

/// One quantity over time, for a panel of time_plots_svg().
struct TimeSeries {
  std::string name;  ///< Shown above its panel, with its unit: "|F| (N)".
  std::vector<std::pair<double, double>> samples;  ///< (t in s, value), t increasing.
};

/// The series as panels stacked over one time axis (s), each scaled to its own range (from 0
/// when all values are positive), with grid lines and their values: about 700 px across.
std::string time_plots_svg(const std::vector<TimeSeries>& series);

}  // namespace conav::report
