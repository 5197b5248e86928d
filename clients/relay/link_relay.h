#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <string>

namespace conav::clients {

/// How the relay impairs the link, the same both ways.
struct Impairment {
  double delay_ms = 0.0;   ///< One-way delay added to every byte.
  double jitter_ms = 0.0;  ///< Each chunk's delay is delay +- a uniform jitter, order kept.
  double kbps = 0.0;       ///< Bandwidth cap each way (kilobits/s); 0 = none.
  double cut_at_s = -1.0;  ///< Seconds after start when the link goes down; < 0 = never.
  double cut_for_s = 0.0;  ///< How long it stays down.
  std::uint64_t seed = 1;  ///< Of the jitter.
};

/// A TCP relay with a bad link inside: every connection accepted on `listen` is forwarded to
/// `target`, each byte delayed by the impairment's one-way delay and jitter (order kept, as
/// TCP keeps it), at most `kbps`, and held during the cut: a real cut loses packets and TCP
/// retransmits them once the link is back, so the bytes arrive late, all at once, and none is
/// lost. New connections during the cut are accepted and held the same way. Loopback
/// addresses only. Runs on one Boost.Asio thread of its own.
class LinkRelay {
 public:
  /// @throws std::runtime_error when an address is not a loopback one or cannot be bound.
  LinkRelay(const std::string& listen, const std::string& target, const Impairment& impairment);
  ~LinkRelay();
  LinkRelay(const LinkRelay&) = delete;
  LinkRelay& operator=(const LinkRelay&) = delete;

  /// "127.0.0.1:PORT" as bound.
  std::string address() const;
  /// When the cut begins and ends, on the steady clock (meaningless without a cut).
  std::chrono::steady_clock::time_point cut_begin() const;
  std::chrono::steady_clock::time_point cut_end() const;
  /// Bytes forwarded so far, toward the target and back.
  std::uint64_t bytes_up() const;
  std::uint64_t bytes_down() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Whether `host` is a loopback address (127.0.0.0/8, ::1) or "localhost".
bool is_loopback_host(const std::string& host);

}  // namespace conav::clients
