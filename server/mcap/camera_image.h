#pragma once

#include "conav/v1/conav.pb.h"
#include "foxglove/CompressedImage.pb.h"

namespace conav::mcap {

/// A robot's camera frame as Foxglove's Image panel takes it (frame "camera", stamped with the
/// image's own stamp): what recordings keep on /robot/camera and the live endpoint sends.
foxglove::CompressedImage compressed_image(const v1::CameraFrame& frame);

}  // namespace conav::mcap
