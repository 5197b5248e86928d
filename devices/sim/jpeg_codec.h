#pragma once

#include <string>
#include <string_view>

#include "server/core/sensing/camera_simulator.h"

namespace conav::devices {

/// JPEG both ways with libjpeg-turbo's TurboJPEG API, as a camera driver's compressed
/// image_transport publisher sends it: 4:2:0 chroma, baseline.
/// @throws std::runtime_error with TurboJPEG's message when it cannot.
std::string encode_jpeg(const sensing::RgbImage& image, int quality = 85);
sensing::RgbImage decode_jpeg(std::string_view jpeg);

}  // namespace conav::devices
