#include "devices/sim/jpeg_codec.h"

#include <turbojpeg.h>

#include <memory>
#include <stdexcept>

namespace conav::devices {
namespace {

struct Handle {
  explicit Handle(tjhandle handle) : h(handle) {
    if (h == nullptr)
      throw std::runtime_error(std::string("TurboJPEG: ") + tjGetErrorStr2(nullptr));
  }
  ~Handle() { tjDestroy(h); }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  [[noreturn]] void fail(const char* what) const {
    throw std::runtime_error(std::string("TurboJPEG ") + what + ": " + tjGetErrorStr2(h));
  }
  tjhandle h;
};

}  // namespace

std::string encode_jpeg(const sensing::RgbImage& image, int quality) {
  const Handle c(tjInitCompress());
  unsigned char* out = nullptr;
  unsigned long size = 0;
  if (tjCompress2(c.h, image.rgb.data(), image.width, 0, image.height, TJPF_RGB, &out, &size,
                  TJSAMP_420, quality, TJFLAG_FASTDCT) != 0) {
    tjFree(out);
    c.fail("compress");
  }
  std::string jpeg(reinterpret_cast<const char*>(out), size);
  tjFree(out);
  return jpeg;
}

sensing::RgbImage decode_jpeg(std::string_view jpeg) {
  const Handle d(tjInitDecompress());
  const auto* in = reinterpret_cast<const unsigned char*>(jpeg.data());
  int w = 0, h = 0, subsampling = 0, colourspace = 0;
  if (tjDecompressHeader3(d.h, in, jpeg.size(), &w, &h, &subsampling, &colourspace) != 0) {
    d.fail("header");
  }
  if (w <= 0 || h <= 0 || w > 8192 || h > 8192)
    throw std::runtime_error("JPEG of an unusable size");
  sensing::RgbImage img;
  img.width = w;
  img.height = h;
  img.rgb.resize(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 3);
  if (tjDecompress2(d.h, in, jpeg.size(), img.rgb.data(), w, 0, h, TJPF_RGB, 0) != 0) {
    d.fail("decompress");
  }
  return img;
}

}  // namespace conav::devices
