#pragma once

#include <cstddef>
#include <string_view>

namespace conav::convert {

/// What the server accepts on the wire, one place for every bound; each is documented in
/// proto/conav/v1/conav.proto beside its field. Past one, a request is INVALID_ARGUMENT and a
/// streamed command or state is answered `rejected`.

/// |speed_mps| of a pilot command, and |velocity_mps| of a planar one (m/s): well past any
/// ground robot or wheelchair, so only garbage is refused.
inline constexpr double kMaxCommandSpeedMps = 10.0;
/// |yaw_rate_radps| of a pilot command (rad/s).
inline constexpr double kMaxCommandYawRateRadps = 20.0;
inline constexpr double kMaxPredictS = 10.0;  ///< PilotCommand.predict_s.
/// |x|, |y| of a robot's pose and of an obstacle's centre (m).
inline constexpr double kMaxCoordinateM = 1e6;
/// Obstacles in an uploaded map.
inline constexpr std::size_t kMaxMapObstacles = 10'000;
/// Grid cells in one MapPart (UploadMapParts, GetMapParts): 1 MiB, well under gRPC's
/// default 4 MiB message.
inline constexpr std::size_t kMaxMapPartCells = 1024 * 1024;
/// Dynamic obstacles in one UpdateObstacles.
inline constexpr std::size_t kMaxDynamicObstacles = 1'000;
/// Beams in one LaserScan (UpdateObstacles.scan): what conav-robot takes from a lidar
/// (devices/dds kMaxScanBeams), past any planar lidar's 0.1 degree; 80 KB.
inline constexpr std::size_t kMaxScanRanges = 20'000;
inline constexpr double kMaxScanRangeM = 1'000.0;  ///< LaserScan.range_max_m.
/// A camera frame's compressed image (CameraFrame.data), its format's length, and how often
/// a session keeps one (faster frames are dropped).
inline constexpr std::size_t kMaxCameraFrameBytes = 1024 * 1024;
inline constexpr std::size_t kMaxCameraFormatBytes = 64;
inline constexpr double kMaxCameraFps = 30.0;
/// Watch snapshots per second: (0, kMaxWatchRateHz]; 0 asks for kDefaultWatchRateHz.
inline constexpr double kMaxWatchRateHz = 50.0;
inline constexpr double kDefaultWatchRateHz = 10.0;
/// The map of a CreateSession that names none.
inline constexpr const char* kDefaultMapId = "default";

/// The physical range of each numeric session override (PlannerOverrides, GuidanceOverrides),
/// by field name; a value outside it is INVALID_ARGUMENT. Wide enough for any real robot and
/// station, narrow enough that no override can make the guidance overflow.
struct OverrideRange {
  std::string_view name;
  double min;
  double max;
  bool min_included;  ///< [min, max] when true, (min, max] when false.
};
inline constexpr OverrideRange kOverrideRanges[] = {
    {"max_nodes", 2, 1e6, true},           // And at most the server's max_tree_nodes.
    {"seed", 0, 4294967295.0, true},       //
    {"clearance_m", 0, 5, true},           // m
    {"k_f", 0, 100, false},                // N per m/s
    {"max_speed_mps", 0, 5, false},        // m/s
    {"d_max_m", 0, 10, false},             // m
    {"q", 0, 100, false},                  // 1/s
    {"d_safe_m2", 0, 25, true},            // m^2
    {"cbf_lookahead_m", 0, 2, false},      // m
    {"max_yaw_rate_radps", 0, 20, false},  // rad/s
};

}  // namespace conav::convert
