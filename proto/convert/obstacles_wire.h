#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include "conav/v1/conav.pb.h"
#include "server/core/guidance/obstacle.h"

namespace conav::convert {

/// Dynamic (and sensed) obstacles by id, as UpdateObstacles carries them: what a robot's
/// laser sends and what the server checks and keeps.
using DynamicObstacles = std::vector<std::pair<std::uint32_t, guidance::MovingCircle>>;
/// @throws WireError for more than kMaxDynamicObstacles, non-finite values, a non-positive
///   radius or a centre beyond kMaxCoordinateM.
DynamicObstacles from_proto(const v1::UpdateObstaclesRequest& request);
void fill(const DynamicObstacles& obstacles,
          google::protobuf::RepeatedPtrField<v1::DynamicObstacle>* out);

}  // namespace conav::convert
