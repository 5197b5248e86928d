#pragma once

#include <memory>
#include <string>

#include "server/core/geometry/distance_field.h"

namespace conav::session {

/// The id a grid is stored under, once, however many maps and sessions use it: the SHA-256 of
/// its size and cells, in hex. Computed once per field (a 4,000 x 4,000 grid takes tens of
/// milliseconds) and remembered while the field lives. Thread-safe.
std::string grid_id(const std::shared_ptr<const geometry::DistanceField>& field);

}  // namespace conav::session
