#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace conav::config {

/// An 8-bit image as map_server reads one: `channels` (1 grey, 3 RGB) values a pixel,
/// row-major, the first row the image's top.
struct MapImage {
  std::uint32_t width = 0, height = 0;
  int channels = 1;
  std::vector<std::uint8_t> pixels;
};

/// Reads an 8-bit PGM (binary P5 or text P2, maxval 255 or less, scaled to 255) or an 8-bit
/// grey or RGB PNG (libpng), by its contents, not its name.
/// @throws std::invalid_argument "PATH: what is wrong": unreadable, another format, another
///   depth, alpha, a size past `max_pixels` or data shorter than the header says.
MapImage read_map_image(const std::string& path, std::uint64_t max_pixels);

/// Writes a grey image as a binary PGM (P5, maxval 255).
/// @throws std::runtime_error naming the file when it cannot be written.
void write_pgm(const std::string& path, const MapImage& image);

}  // namespace conav::config
