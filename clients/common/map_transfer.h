#pragma once

#include <string>

#include "conav/v1/conav.grpc.pb.h"
#include "server/core/geometry/map.h"

namespace conav::clients {

/// Maps to and from a conav-server in MapParts (UploadMapParts, GetMapParts), so that a grid of
/// any size the server takes (up to 4,096 x 4,096 cells) passes gRPC's default 4 MiB limit.
/// `ctx` carries the caller's credentials.

/// Uploads `map` named `name`; returns what the server answered (its id, the map without cells).
/// @throws std::runtime_error "CODE: message" when the server refuses it.
v1::MapInfo upload_map(v1::CoNav::Stub& stub, grpc::ClientContext& ctx, const geometry::Map& map,
                       const std::string& name);

/// Map `map_id` with its grid's cells; `name` (optional) gets its name.
/// @throws std::runtime_error "CODE: message" when the server refuses, or the parts do not make
///   the grid the first one announced.
geometry::Map download_map(v1::CoNav::Stub& stub, grpc::ClientContext& ctx,
                           const std::string& map_id, std::string* name = nullptr);

}  // namespace conav::clients
