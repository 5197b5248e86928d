#include "server/report/grid_image.h"

#include <png.h>

#include <algorithm>
#include <stdexcept>
#include <vector>

namespace conav::report {
namespace {

std::string base64(const std::vector<std::uint8_t>& in) {
  static constexpr char kDigits[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((in.size() + 2) / 3 * 4);
  for (std::size_t i = 0; i < in.size(); i += 3) {
    const std::uint32_t n = (std::uint32_t{in[i]} << 16) |
                            (i + 1 < in.size() ? std::uint32_t{in[i + 1]} << 8 : 0) |
                            (i + 2 < in.size() ? std::uint32_t{in[i + 2]} : 0);
    out += kDigits[(n >> 18) & 63];
    out += kDigits[(n >> 12) & 63];
    out += i + 1 < in.size() ? kDigits[(n >> 6) & 63] : '=';
    out += i + 2 < in.size() ? kDigits[n & 63] : '=';
  }
  return out;
}

/// How much a cell shows: unknown ranks between the in-between cells and occupied.
int rank(std::uint8_t v) { return v == geometry::OccupancyGrid::kUnknown ? 99 : v; }

}  // namespace

std::string grid_png_data_uri(const geometry::OccupancyGrid& g) {
  const std::uint32_t k = std::max<std::uint32_t>(
      1, (std::max(g.width, g.height) + kMaxGridImagePx - 1) / kMaxGridImagePx);
  const std::uint32_t w = (g.width + k - 1) / k, h = (g.height + k - 1) / k;
  std::vector<std::uint8_t> px(std::size_t{w} * h * 2);  // Grey and alpha.
  for (std::uint32_t row = 0; row < h; ++row) {
    const std::uint32_t y0 = (h - 1 - row) * k;
    for (std::uint32_t col = 0; col < w; ++col) {
      std::uint8_t v = 0;
      for (std::uint32_t y = y0; y < std::min(y0 + k, g.height); ++y) {
        for (std::uint32_t x = col * k; x < std::min(col * k + k, g.width); ++x) {
          const std::uint8_t c = g.cells[g.index(x, y)];
          if (rank(c) > rank(v)) v = c;
        }
      }
      std::uint8_t* p = &px[(std::size_t{row} * w + col) * 2];
      if (v == geometry::OccupancyGrid::kUnknown) {
        p[0] = 150;
        p[1] = 120;
      } else {
        p[0] = static_cast<std::uint8_t>(255 - v * 255 / 100);
        p[1] = static_cast<std::uint8_t>(v * 255 / 100);
      }
    }
  }
  png_image png{};
  png.version = PNG_IMAGE_VERSION;
  png.width = w;
  png.height = h;
  png.format = PNG_FORMAT_GA;
  png_alloc_size_t size = 0;
  if (png_image_write_to_memory(&png, nullptr, &size, 0, px.data(), 0, nullptr) == 0) {
    throw std::runtime_error(std::string("grid picture: ") + png.message);
  }
  std::vector<std::uint8_t> bytes(size);
  if (png_image_write_to_memory(&png, bytes.data(), &size, 0, px.data(), 0, nullptr) == 0) {
    throw std::runtime_error(std::string("grid picture: ") + png.message);
  }
  bytes.resize(size);
  return "data:image/png;base64," + base64(bytes);
}

}  // namespace conav::report
