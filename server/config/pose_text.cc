#include "server/config/pose_text.h"

#include <charconv>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace conav::config {

geometry::Pose2 parse_pose_text(const std::string& text) {
  const auto bad = [&] {
    return std::invalid_argument("'" + text +
                                 "' is not a pose: expected x,y,theta (m, m, rad), e.g. 1,5,0");
  };
  std::vector<double> v;
  const char* p = text.data();
  const char* end = text.data() + text.size();
  while (p <= end && v.size() < 4) {
    double value = 0.0;
    const auto [next, ec] = std::from_chars(p, end, value);
    if (ec != std::errc() || !std::isfinite(value)) throw bad();
    v.push_back(value);
    if (next == end) break;
    if (*next != ',') throw bad();
    p = next + 1;
  }
  if (v.size() != 3) throw bad();
  return geometry::Pose2{v[0], v[1], v[2]};
}

}  // namespace conav::config
