#pragma once

#include <cstddef>

namespace conav::convert {

/// What the server accepts on the wire, one place for every bound; each is documented in
/// proto/conav/v1/conav.proto beside its field. Past one, a request is INVALID_ARGUMENT and a
/// streamed command or state is answered `rejected`.

/// |speed_mps| of a pilot command, and |velocity_mps| of a planar one (m/s): well past any
/// ground robot or wheelchair, so only garbage is refused.
inline constexpr double kMaxCommandSpeedMps = 10.0;
/// |yaw_rate_radps| of a pilot command (rad/s).
inline constexpr double kMaxCommandYawRateRadps = 20.0;
/// |x|, |y| of a robot's pose and of an obstacle's centre (m).
inline constexpr double kMaxCoordinateM = 1e6;
/// Obstacles in an uploaded map.
inline constexpr std::size_t kMaxMapObstacles = 10'000;
/// Dynamic obstacles in one UpdateObstacles.
inline constexpr std::size_t kMaxDynamicObstacles = 1'000;
/// Watch snapshots per second: (0, kMaxWatchRateHz]; 0 asks for kDefaultWatchRateHz.
inline constexpr double kMaxWatchRateHz = 50.0;
inline constexpr double kDefaultWatchRateHz = 10.0;
/// The map of a CreateSession that names none.
inline constexpr const char* kDefaultMapId = "default";

}  // namespace conav::convert
