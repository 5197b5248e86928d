#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "server/session/credentials.h"

namespace conav::session {

/// What an API key may do with server-wide calls and with sessions it did not get a token for.
enum class Role {
  kAdmin,     ///< Sees and closes every session; every map.
  kOperator,  ///< Creates sessions and maps; sees and closes its own.
};

/// Who makes a server-wide call: the key's name (sessions and maps are owned by it) and role.
struct Caller {
  std::string name;
  Role role = Role::kOperator;
};

/// The API keys of `auth.api_keys_file`: one `NAME ROLE KEY` line per key (ROLE `admin` or
/// `operator`; KEY at least 16 characters), `#` comments and blank lines ignored. Keys are
/// kept only as hashes. Without a file (`open()`), server-wide calls need no key and are made
/// as kOpenCaller: for loopback and trusted networks only (the server refuses to listen
/// elsewhere that way unless told `insecure: true`).
class ApiKeys {
 public:
  /// No keys: every server-wide call is kOpenCaller's.
  static ApiKeys open() { return {}; }
  /// @throws std::invalid_argument "SOURCE:LINE: what is wrong" (a malformed line, an unknown
  ///   role, a short key, a name or key given twice, no key at all).
  static ApiKeys parse(const std::string& text, const std::string& source);
  static ApiKeys load(const std::string& path);

  bool enabled() const { return !keys_.empty(); }
  /// The caller a key belongs to, or nothing; every stored key is compared, in constant time.
  std::optional<Caller> find(std::string_view key) const;

 private:
  struct Entry {
    Caller caller;
    SecretHash hash;
  };
  std::vector<Entry> keys_;
};

/// The caller of server-wide calls when no API keys are configured.
inline const Caller kOpenCaller{"open", Role::kOperator};

}  // namespace conav::session
