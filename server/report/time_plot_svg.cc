#include "server/report/time_plot_svg.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace conav::report {
namespace {

/// A round step for about `n` grid lines over `range`.
double nice_step(double range, int n) {
  const double raw = range / n;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (const double m : {1.0, 2.0, 5.0, 10.0}) {
    if (m * p >= raw) return m * p;
  }
  return 10.0 * p;
}

}  // namespace

std::string time_plots_svg(const std::vector<TimeSeries>& series) {
  constexpr double kWidth = 700, kPanel = 150, kLeft = 60, kRight = 15, kTop = 25, kGap = 30;
  double t0 = 0.0, t1 = 1.0;
  bool any = false;
  for (const TimeSeries& s : series) {
    for (const auto& [t, v] : s.samples) {
      t0 = any ? std::min(t0, t) : t;
      t1 = any ? std::max(t1, t) : t;
      any = true;
    }
  }
  if (t1 - t0 < 1e-9) t1 = t0 + 1.0;
  const double height = kTop + series.size() * (kPanel + kGap) + 20;
  std::ostringstream o;
  o.setf(std::ios::fixed);
  o.precision(1);
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << kWidth << "\" height=\"" << height
    << "\" viewBox=\"0 0 " << kWidth << ' ' << height << "\" font-family=\"sans-serif\" "
    << "font-size=\"11\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  const double plot_w = kWidth - kLeft - kRight;
  const auto x_of = [&](double t) { return kLeft + plot_w * (t - t0) / (t1 - t0); };
  for (std::size_t k = 0; k < series.size(); ++k) {
    const TimeSeries& s = series[k];
    const double top = kTop + k * (kPanel + kGap);
    double lo = 0.0, hi = 0.0;
    bool first = true;
    for (const auto& [t, v] : s.samples) {
      if (!std::isfinite(v)) continue;
      lo = first ? v : std::min(lo, v);
      hi = first ? v : std::max(hi, v);
      first = false;
    }
    lo = std::min(lo, 0.0);
    if (hi - lo < 1e-9) hi = lo + 1.0;
    const auto y_of = [&](double v) { return top + kPanel - kPanel * (v - lo) / (hi - lo); };
    o << "<g class=\"plot\" id=\"plot-" << k << "\">\n";
    o << "<text x=\"" << kLeft << "\" y=\"" << top - 6 << "\" font-size=\"13\">" << s.name
      << "</text>\n";
    o << "<rect x=\"" << kLeft << "\" y=\"" << top << "\" width=\"" << plot_w << "\" height=\""
      << kPanel << "\" fill=\"none\" stroke=\"#999\"/>\n";
    const double step = nice_step(hi - lo, 4);
    for (double v = std::ceil(lo / step) * step; v <= hi + 1e-12; v += step) {
      std::ostringstream label;  // As short as the step allows: 0.5, 20, 1e+03.
      label << (std::abs(v) < 1e-12 ? 0.0 : v);
      o << "<line x1=\"" << kLeft << "\" y1=\"" << y_of(v) << "\" x2=\"" << kLeft + plot_w
        << "\" y2=\"" << y_of(v) << "\" stroke=\"#eee\"/>\n<text x=\"" << kLeft - 5 << "\" y=\""
        << y_of(v) + 4 << "\" text-anchor=\"end\">" << label.str() << "</text>\n";
    }
    o << "<polyline fill=\"none\" stroke=\"#1f77b4\" stroke-width=\"1.2\" points=\"";
    o.precision(1);
    for (const auto& [t, v] : s.samples) {
      if (std::isfinite(v)) o << x_of(t) << ',' << y_of(v) << ' ';
    }
    o << "\"/>\n</g>\n";
  }
  const double bottom = kTop + series.size() * (kPanel + kGap) - kGap;
  const double tstep = nice_step(t1 - t0, 8);
  for (double t = std::ceil(t0 / tstep) * tstep; t <= t1 + 1e-9; t += tstep) {
    std::ostringstream label;
    label << t;
    o << "<text x=\"" << x_of(t) << "\" y=\"" << bottom + 14 << "\" text-anchor=\"middle\">"
      << label.str() << "</text>\n";
  }
  o << "<text x=\"" << kLeft + plot_w << "\" y=\"" << bottom + 28
    << "\" text-anchor=\"end\">time (s)</text>\n</svg>\n";
  return o.str();
}

}  // namespace conav::report
