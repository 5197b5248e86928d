#include "server/session/credentials.h"

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <vector>

#include <openssl/crypto.h>
#include <openssl/evp.h>
#include <sys/random.h>

namespace conav::session {

std::string random_hex(std::size_t bytes, std::string_view prefix) {
  std::vector<unsigned char> raw(bytes);
  std::size_t got = 0;
  while (got < bytes) {
    const ssize_t n = getrandom(raw.data() + got, bytes - got, 0);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error(std::string("getrandom failed: ") + std::strerror(errno));
    }
    got += static_cast<std::size_t>(n);
  }
  static const char* kHex = "0123456789abcdef";
  std::string out(prefix);
  out.reserve(prefix.size() + 2 * bytes);
  for (unsigned char b : raw) {
    out += kHex[b >> 4];
    out += kHex[b & 0xF];
  }
  return out;
}

SecretHash hash_secret(std::string_view secret) {
  SecretHash h{};
  unsigned int len = 0;
  if (EVP_Digest(secret.data(), secret.size(), h.data(), &len, EVP_sha256(), nullptr) != 1 ||
      len != h.size()) {
    throw std::runtime_error("SHA-256 failed");
  }
  return h;
}

bool same_hash(const SecretHash& a, const SecretHash& b) {
  return CRYPTO_memcmp(a.data(), b.data(), a.size()) == 0;
}

std::string to_hex(const SecretHash& hash) {
  static constexpr char kDigits[] = "0123456789abcdef";
  std::string out;
  out.reserve(2 * hash.size());
  for (const unsigned char b : hash) {
    out.push_back(kDigits[b >> 4]);
    out.push_back(kDigits[b & 0xf]);
  }
  return out;
}

SecretHash hash_from_hex(std::string_view hex) {
  const auto digit = [&](char c) -> int {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    throw std::invalid_argument("a secret's hash must be hex digits");
  };
  SecretHash h{};
  if (hex.size() != 2 * h.size()) {
    throw std::invalid_argument("a secret's hash must be 64 hex digits, got " +
                                std::to_string(hex.size()));
  }
  for (std::size_t i = 0; i < h.size(); ++i) {
    h[i] = static_cast<unsigned char>(digit(hex[2 * i]) * 16 + digit(hex[2 * i + 1]));
  }
  return h;
}

}  // namespace conav::session
