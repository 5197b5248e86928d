#include "server/mcap/camera_image.h"

#include <algorithm>
#include <cmath>

namespace conav::mcap {

foxglove::CompressedImage compressed_image(const v1::CameraFrame& frame) {
  foxglove::CompressedImage image;
  const double t = frame.image_stamp_s();
  const double whole = std::floor(t);
  image.mutable_timestamp()->set_seconds(static_cast<std::int64_t>(whole));
  image.mutable_timestamp()->set_nanos(
      std::min(999'999'999, static_cast<std::int32_t>(std::lround((t - whole) * 1e9))));
  image.set_frame_id("camera");
  image.set_data(frame.data());
  image.set_format(frame.format());
  return image;
}

}  // namespace conav::mcap
