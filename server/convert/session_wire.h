#pragma once

#include <chrono>
#include <cstdint>
#include <utility>
#include <vector>

#include "conav/v1/conav.pb.h"
#include "server/session/session.h"
#include "server/session/session_manager.h"

namespace conav::convert {

/// Sessions between conav.v1 and the session layer: requests in (checked), what observers
/// see out. Checks throw session::ServiceError(kInvalidArgument) naming the field and value.

/// The request with the server's parameters `defaults` and the client's overrides applied.
/// An empty map id is kDefaultMapId. @throws ServiceError for non-finite poses.
session::SessionRequest from_proto(const v1::CreateSessionRequest& request,
                                   const session::ServerParams& defaults);

void fill(const session::SessionInfo& info, v1::SessionInfo* out);
v1::SessionState to_proto(session::SessionState state);

/// A snapshot; `path` (the suggested path, start to goal) is sent only when non-empty.
void fill(const session::Snapshot& snapshot, const std::vector<geometry::Pose2>& path,
          v1::SessionSnapshot* out);

using DynamicObstacles = std::vector<std::pair<std::uint32_t, guidance::MovingCircle>>;
/// @throws ServiceError for more than kMaxDynamicObstacles, non-finite values, a non-positive
///   radius or a centre beyond kMaxCoordinateM.
DynamicObstacles from_proto(const v1::UpdateObstaclesRequest& request);
void fill(const DynamicObstacles& obstacles,
          google::protobuf::RepeatedPtrField<v1::DynamicObstacle>* out);

/// The period between snapshots a Watch asks for. @throws ServiceError outside
///   (0, kMaxWatchRateHz] (0 means kDefaultWatchRateHz).
std::chrono::nanoseconds watch_period(const v1::WatchRequest& request);

}  // namespace conav::convert
