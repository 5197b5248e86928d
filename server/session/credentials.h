#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <string_view>

namespace conav::session {

/// `bytes` bytes from the operating system's cryptographic source (getrandom(2)), as
/// lowercase hex after `prefix`. Session ids and every secret (tokens) are drawn here, each
/// independently. @throws std::runtime_error when the source fails.
std::string random_hex(std::size_t bytes, std::string_view prefix = "");

/// Secrets (session and watch tokens, API keys) are kept only as their SHA-256.
using SecretHash = std::array<unsigned char, 32>;
SecretHash hash_secret(std::string_view secret);
/// Constant time in the content: no timing tells how much of a guess was right.
bool same_hash(const SecretHash& a, const SecretHash& b);
/// A hash as 64 lowercase hex digits (how stores keep it), and back.
std::string to_hex(const SecretHash& hash);
/// @throws std::invalid_argument for anything but 64 hex digits.
SecretHash hash_from_hex(std::string_view hex);

/// Bytes of randomness in a session token or a watch token (256 bits).
inline constexpr std::size_t kTokenBytes = 32;
/// Bytes of randomness in a session id (after its "s" prefix): unguessable, though not secret.
inline constexpr std::size_t kSessionIdBytes = 12;

}  // namespace conav::session
