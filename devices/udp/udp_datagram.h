#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>

#include <Eigen/Core>

namespace conav::devices::udp {

/// The haptic UDP datagram, 56 bytes, little-endian:
///
///   0  u32  magic "CNV1"          24 f64×3 payload: stylus position (m, device frame)
///   4  u8   version (1)                     or force (N, device frame)
///   5  u8   kind: 1 stylus, 2 force   48 u8   buttons (bit 0), stylus only
///   6  u16  reserved (0)              49 u8×3 reserved (0)
///   8  u64  sequence number          52 u32  CRC-32 (IEEE) of bytes 0..51
///   16 i64  sender's time (ns, its own monotonic clock)
inline constexpr std::size_t kDatagramSize = 56;
using Bytes = std::array<std::uint8_t, kDatagramSize>;

enum class Kind : std::uint8_t { kStylus = 1, kForce = 2 };

struct Datagram {
  Kind kind = Kind::kStylus;
  std::uint64_t seq = 0;
  std::int64_t stamp_ns = 0;
  Eigen::Vector3d payload = Eigen::Vector3d::Zero();
  bool button = false;
};

Bytes encode(const Datagram& d);

/// Why a datagram was refused.
enum class Malformed : std::uint8_t {
  kSize,
  kMagic,
  kVersion,
  kKind,
  kChecksum,
  kNonFinite,
  kOutOfRange,
};

struct Decoded {
  std::optional<Datagram> datagram;
  Malformed reason = Malformed::kSize;  ///< When there is no datagram.
};

/// Checks size, magic, version, kind, checksum, finiteness and range (|position| <= 1 m,
/// |force| <= 100 N) before anything is used.
Decoded decode(std::span<const std::uint8_t> bytes);

/// The receiving side's bookkeeping: datagrams out of order (a sequence number not above the
/// last accepted) and stale ones (delayed past `max_delay_ns` relative to the fastest seen,
/// judged on the receiver's clock, so the two clocks need not agree) are refused and counted.
class Receiver {
 public:
  explicit Receiver(std::int64_t max_delay_ns) : max_delay_ns_(max_delay_ns) {}

  struct Counts {
    std::uint64_t accepted = 0, malformed = 0, reordered = 0, stale = 0;
  };
  /// The datagram to act on, or nothing (and a count) when it must not be acted on.
  std::optional<Datagram> accept(std::span<const std::uint8_t> bytes, Kind expected,
                                 std::int64_t received_ns);
  const Counts& counts() const { return counts_; }

 private:
  std::int64_t max_delay_ns_;
  std::optional<std::uint64_t> last_seq_;
  std::optional<std::int64_t> min_offset_ns_;  ///< min(received - stamp): the fastest path.
  Counts counts_;
};

}  // namespace conav::devices::udp
