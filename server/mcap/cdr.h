#pragma once

#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>

namespace conav::mcap::cdr {

/// ROS 2's serialized form of a message (what rmw hands rosbag2 and what a `cdr` channel of a
/// ros2-profile MCAP carries): the 4-byte encapsulation header of plain little-endian CDR
/// (00 01 00 00), then the fields in order, little-endian, each primitive aligned to its own
/// size counted from the end of that header. Strings are a uint32 length that counts a
/// closing NUL, the bytes and the NUL; sequences a uint32 count and their elements; fixed
/// arrays their elements only.
class Writer {
 public:
  Writer() { buf_.assign("\x00\x01\x00\x00", 4); }

  template <class T>
  requires std::is_arithmetic_v<T>
  void put(T v) {
    align(sizeof(T));
    using U = std::conditional_t<
        sizeof(T) == 8, std::uint64_t,
        std::conditional_t<sizeof(T) == 4, std::uint32_t,
                           std::conditional_t<sizeof(T) == 2, std::uint16_t, std::uint8_t>>>;
    U bits = 0;
    std::memcpy(&bits, &v, sizeof(T));
    for (std::size_t i = 0; i < sizeof(T); ++i) buf_.push_back(static_cast<char>(bits >> (8 * i)));
  }
  void str(std::string_view s) {
    put(static_cast<std::uint32_t>(s.size() + 1));
    buf_.append(s);
    buf_.push_back('\0');
  }
  /// A sequence's length; its elements follow.
  void count(std::size_t n) { put(static_cast<std::uint32_t>(n)); }
  /// A uint8[] or int8[] sequence, length included.
  void octets(std::string_view bytes) {
    count(bytes.size());
    buf_.append(bytes);
  }
  const std::string& bytes() const { return buf_; }

 private:
  void align(std::size_t n) {
    while ((buf_.size() - 4) % n != 0) buf_.push_back('\0');
  }
  std::string buf_;
};

/// Reads what Writer writes (little-endian CDR only); every read checks what is left.
/// @throws std::runtime_error for a short message, a big-endian or unknown encapsulation, a
///   string without its NUL or a count past the message's end.
class Reader {
 public:
  explicit Reader(std::string_view data) : data_(data) {
    if (data.size() < 4 || data[0] != 0 || data[1] != 1) {
      throw std::runtime_error("not a little-endian CDR message");
    }
    at_ = 4;
  }

  template <class T>
  requires std::is_arithmetic_v<T> T get() {
    align(sizeof(T));
    need(sizeof(T));
    std::uint64_t bits = 0;
    for (std::size_t i = 0; i < sizeof(T); ++i) {
      bits |= static_cast<std::uint64_t>(static_cast<unsigned char>(data_[at_ + i])) << (8 * i);
    }
    at_ += sizeof(T);
    T v;
    if constexpr (sizeof(T) == 8) {
      std::memcpy(&v, &bits, 8);
    } else if constexpr (sizeof(T) == 4) {
      const auto b = static_cast<std::uint32_t>(bits);
      std::memcpy(&v, &b, 4);
    } else if constexpr (sizeof(T) == 2) {
      const auto b = static_cast<std::uint16_t>(bits);
      std::memcpy(&v, &b, 2);
    } else {
      const auto b = static_cast<std::uint8_t>(bits);
      std::memcpy(&v, &b, 1);
    }
    return v;
  }
  std::string str() {
    const auto n = get<std::uint32_t>();
    need(n);
    if (n == 0 || data_[at_ + n - 1] != '\0') throw std::runtime_error("a CDR string without NUL");
    std::string s(data_.substr(at_, n - 1));
    at_ += n;
    return s;
  }
  /// A sequence's length, checked against what is left at `min_element_bytes` each.
  std::size_t count(std::size_t min_element_bytes) {
    const auto n = get<std::uint32_t>();
    if (min_element_bytes > 0 && n > (data_.size() - at_) / min_element_bytes) {
      throw std::runtime_error("a CDR sequence longer than its message");
    }
    return n;
  }
  std::string_view octets() {
    const std::size_t n = count(1);
    const std::string_view out = data_.substr(at_, n);
    at_ += n;
    return out;
  }

 private:
  void align(std::size_t n) {
    while ((at_ - 4) % n != 0) ++at_;
  }
  void need(std::size_t n) const {
    if (at_ > data_.size() || data_.size() - at_ < n) {
      throw std::runtime_error("a CDR message shorter than its fields");
    }
  }
  std::string_view data_;
  std::size_t at_ = 0;
};

}  // namespace conav::mcap::cdr
