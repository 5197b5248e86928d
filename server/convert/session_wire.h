#pragma once

#include <chrono>
#include <cstdint>
#include <utility>
#include <vector>

#include "conav/v1/conav.pb.h"
#include "proto/convert/obstacles_wire.h"
#include "server/session/session.h"
#include "server/session/session_manager.h"

namespace conav::convert {

/// Sessions between conav.v1 and the session layer (the server's side of the wire): requests
/// in (checked), what observers see out. Checks throw WireError naming the field and value.

/// The request with the server's parameters `defaults` and the client's overrides applied.
/// An empty map id is kDefaultMapId. @throws WireError for non-finite poses or overrides
/// out of range.
session::SessionRequest from_proto(const v1::CreateSessionRequest& request,
                                   const session::ServerParams& defaults);

void fill(const session::SessionInfo& info, v1::SessionInfo* out);
v1::SessionState to_proto(session::SessionState state);

/// A snapshot; `path` (the suggested path, start to goal) is sent only when non-empty.
void fill(const session::Snapshot& snapshot, const std::vector<geometry::Pose2>& path,
          v1::SessionSnapshot* out);

/// The period between snapshots a Watch asks for. @throws WireError outside
///   (0, kMaxWatchRateHz] (0 means kDefaultWatchRateHz).
std::chrono::nanoseconds watch_period(const v1::WatchRequest& request);

}  // namespace conav::convert
