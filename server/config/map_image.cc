#include "server/config/map_image.h"

#include <png.h>

#include <cctype>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <stdexcept>

namespace conav::config {
namespace {

[[noreturn]] void fail(const std::string& path, const std::string& what) {
  throw std::invalid_argument(path + ": " + what);
}

void check_size(const std::string& path, std::uint64_t w, std::uint64_t h, std::uint64_t max) {
  if (w == 0 || h == 0) fail(path, "the image has no pixels");
  if (w * h > max) {
    fail(path, "the image is " + std::to_string(w) + " x " + std::to_string(h) +
                   " pixels, past the limit of " + std::to_string(max) + " cells");
  }
}

/// PGM (Netpbm): "P5" or "P2", whitespace and comments, width, height, maxval, then the
/// pixels (binary: one byte each after a single whitespace; text: decimal numbers).
MapImage read_pgm(const std::string& path, const std::string& bytes, std::uint64_t max_pixels) {
  std::size_t at = 2;
  const auto next_number = [&](const char* what) -> std::uint64_t {
    for (;;) {
      while (at < bytes.size() && std::isspace(static_cast<unsigned char>(bytes[at]))) ++at;
      if (at < bytes.size() && bytes[at] == '#') {
        while (at < bytes.size() && bytes[at] != '\n') ++at;
        continue;
      }
      break;
    }
    if (at >= bytes.size() || !std::isdigit(static_cast<unsigned char>(bytes[at]))) {
      fail(path, std::string("PGM: expected the ") + what);
    }
    std::uint64_t v = 0;
    while (at < bytes.size() && std::isdigit(static_cast<unsigned char>(bytes[at]))) {
      v = v * 10 + static_cast<std::uint64_t>(bytes[at++] - '0');
      if (v > 1'000'000'000) fail(path, std::string("PGM: the ") + what + " is too large");
    }
    return v;
  };
  const bool binary = bytes[1] == '5';
  MapImage img;
  const std::uint64_t w = next_number("width"), h = next_number("height");
  check_size(path, w, h, max_pixels);
  const std::uint64_t maxval = next_number("maxval");
  if (maxval == 0 || maxval > 255) {
    fail(path, "PGM maxval " + std::to_string(maxval) + ": only 8-bit images (maxval <= 255)");
  }
  img.width = static_cast<std::uint32_t>(w);
  img.height = static_cast<std::uint32_t>(h);
  img.channels = 1;
  const std::size_t n = static_cast<std::size_t>(w * h);
  img.pixels.resize(n);
  const auto scale = [&](std::uint64_t v) {
    return static_cast<std::uint8_t>((v * 255 + maxval / 2) / maxval);
  };
  if (binary) {
    ++at;  // The single whitespace after maxval.
    if (bytes.size() < at + n) {
      fail(path, "PGM: " + std::to_string(w) + " x " + std::to_string(h) + " needs " +
                     std::to_string(n) + " bytes of pixels, the file has " +
                     std::to_string(bytes.size() > at ? bytes.size() - at : 0));
    }
    for (std::size_t i = 0; i < n; ++i) {
      const auto v = static_cast<std::uint8_t>(bytes[at + i]);
      if (v > maxval) fail(path, "PGM: a pixel above maxval");
      img.pixels[i] = scale(v);
    }
  } else {
    for (std::size_t i = 0; i < n; ++i) {
      const std::uint64_t v = next_number("pixel");
      if (v > maxval) fail(path, "PGM: a pixel above maxval");
      img.pixels[i] = scale(v);
    }
  }
  return img;
}

MapImage read_png(const std::string& path, std::uint64_t max_pixels) {
  png_image png{};
  png.version = PNG_IMAGE_VERSION;
  if (png_image_begin_read_from_file(&png, path.c_str()) == 0) {
    fail(path, std::string("PNG: ") + png.message);
  }
  const std::unique_ptr<png_image, void (*)(png_image*)> guard(&png, png_image_free);
  if ((png.format & PNG_FORMAT_FLAG_LINEAR) != 0) {
    fail(path, "PNG: only 8-bit images (this one is 16-bit)");
  }
  if ((png.format & PNG_FORMAT_FLAG_ALPHA) != 0) {
    fail(path, "PNG: an alpha channel; map images are 8-bit grey or RGB");
  }
  check_size(path, png.width, png.height, max_pixels);
  MapImage img;
  img.width = png.width;
  img.height = png.height;
  img.channels = (png.format & PNG_FORMAT_FLAG_COLOR) != 0 ? 3 : 1;
  png.format = img.channels == 3 ? PNG_FORMAT_RGB : PNG_FORMAT_GRAY;
  img.pixels.resize(PNG_IMAGE_SIZE(png));
  if (png_image_finish_read(&png, nullptr, img.pixels.data(), 0, nullptr) == 0) {
    fail(path, std::string("PNG: ") + png.message);
  }
  return img;
}

}  // namespace

MapImage read_map_image(const std::string& path, std::uint64_t max_pixels) {
  // A map's image is a file of bounded size: never a device or a pipe read without end.
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status)) fail(path, "cannot be read (the map's image)");
  if (!std::filesystem::is_regular_file(status)) fail(path, "is not a regular file");
  // Text PGM, the largest form: up to four bytes a pixel, plus a header.
  const std::uint64_t max_bytes = 4 * max_pixels + 4096;
  if (std::filesystem::file_size(path, ec) > max_bytes || ec) {
    fail(path, "is larger than any image of at most " + std::to_string(max_pixels) + " cells");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path, "cannot be read (the map's image)");
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (bytes.size() >= 2 && bytes[0] == 'P' && (bytes[1] == '5' || bytes[1] == '2')) {
    return read_pgm(path, bytes, max_pixels);
  }
  if (bytes.size() >= 8 && bytes.compare(0, 8, "\x89PNG\r\n\x1a\n") == 0) {
    in.close();
    return read_png(path, max_pixels);
  }
  fail(path, "is neither a PGM (P5, P2) nor a PNG image");
}

void write_pgm(const std::string& path, const MapImage& image) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << "P5\n" << image.width << " " << image.height << "\n255\n";
  out.write(reinterpret_cast<const char*>(image.pixels.data()),
            static_cast<std::streamsize>(image.pixels.size()));
  out.close();
  if (!out) throw std::runtime_error(path + ": cannot be written");
}

}  // namespace conav::config
