#include "server/session/api_keys.h"

#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

namespace conav::session {

ApiKeys ApiKeys::parse(const std::string& text, const std::string& source) {
  ApiKeys keys;
  std::istringstream in(text);
  std::string line;
  std::set<std::string> names;
  std::set<std::string> seen_hashes;
  for (int number = 1; std::getline(in, line); ++number) {
    const std::string where = source + ":" + std::to_string(number) + ": ";
    if (const auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
    std::istringstream words(line);
    std::string name, role, key, extra;
    if (!(words >> name)) continue;  // Blank or a comment.
    if (!(words >> role >> key) || (words >> extra)) {
      throw std::invalid_argument(where + "expected NAME ROLE KEY");
    }
    Entry e;
    e.caller.name = name;
    if (role == "admin") {
      e.caller.role = Role::kAdmin;
    } else if (role == "operator") {
      e.caller.role = Role::kOperator;
    } else {
      throw std::invalid_argument(where + "role must be admin or operator, got '" + role + "'");
    }
    if (key.size() < 16) {
      throw std::invalid_argument(where + "key of '" + name +
                                  "' is shorter than 16 characters; use e.g. openssl rand -hex 32");
    }
    if (!names.insert(name).second) {
      throw std::invalid_argument(where + "name '" + name + "' is given twice");
    }
    e.hash = hash_secret(key);
    if (!seen_hashes.insert(std::string(e.hash.begin(), e.hash.end())).second) {
      throw std::invalid_argument(where + "the key of '" + name + "' is another's too");
    }
    keys.keys_.push_back(std::move(e));
  }
  if (keys.keys_.empty()) throw std::invalid_argument(source + ": no keys in it");
  return keys;
}

ApiKeys ApiKeys::load(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw std::invalid_argument(path + ": cannot read the API keys file");
  std::ostringstream text;
  text << f.rdbuf();
  return parse(text.str(), path);
}

std::optional<Caller> ApiKeys::find(std::string_view key) const {
  const SecretHash h = hash_secret(key);
  std::optional<Caller> found;
  for (const Entry& e : keys_) {
    if (same_hash(e.hash, h)) found = e.caller;  // No early exit: every key is compared.
  }
  return found;
}

}  // namespace conav::session
