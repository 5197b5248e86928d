#pragma once

// Reading a YAML mapping through a param_fields.h visitor: for the config readers here and
// in the mains (conav-server reads its own file with it).

#include <set>
#include <stdexcept>
#include <string>
#include <type_traits>

#include <yaml-cpp/yaml.h>

namespace conav::config::detail {

[[noreturn]] inline void fail(const std::string& source, const std::string& what) {
  throw std::invalid_argument(source + ": " + what);
}

/// A mapping's key as text. YAML allows any node as a key ("[a]: 1"); ours are plain names.
/// @throws std::invalid_argument otherwise.
inline std::string key_of(const YAML::Node& key, const std::string& source,
                          const std::string& where) {
  if (!key.IsScalar()) fail(source, "a key in " + where + " must be a plain name");
  return key.Scalar();
}

/// A value that must be a single string. @throws std::invalid_argument otherwise.
inline std::string scalar_string(const YAML::Node& node, const std::string& source,
                                 const std::string& what) {
  if (!node.IsScalar()) fail(source, what + " must be a single value");
  return node.Scalar();
}

template <class T>
void read_value(const YAML::Node& node, T& out, const std::string& source,
                const std::string& where) {
  if (!node.IsScalar()) fail(source, where + " must be a single value");
  try {
    if constexpr (std::is_same_v<T, bool>) {
      out = node.as<bool>();
    } else if constexpr (std::is_integral_v<T>) {
      const long long v = node.as<long long>();
      if (v < 0) fail(source, where + " must not be negative, got " + node.Scalar());
      out = static_cast<T>(v);
    } else {
      out = node.as<T>();
    }
  } catch (const YAML::Exception&) {
    const char* kind = std::is_same_v<T, bool> ? "true or false"
                       : std::is_integral_v<T> ? "a whole number"
                                               : "a number";
    fail(source, where + " must be " + kind + ", got '" + node.Scalar() + "'");
  }
}

/// Sets every field `visit` names from the mapping `node` (absent keys stay as they are) and
/// refuses keys it does not name. `section` prefixes the names in messages.
template <class Visit>
void read_section(const YAML::Node& node, const std::string& section, Visit&& visit,
                  const std::string& source) {
  if (!node) return;
  if (!node.IsMap()) fail(source, section + " must be a mapping of keys");
  std::set<std::string> keys;
  visit([&](const char* key, auto& field) {
    keys.insert(key);
    if (const YAML::Node v = node[key]) read_value(v, field, source, section + "." + key);
  });
  for (const auto& kv : node) {
    const std::string key = key_of(kv.first, source, section);
    if (!keys.contains(key)) fail(source, "unknown key '" + key + "' in " + section);
  }
}

/// Parses YAML text; an empty document is an empty mapping.
inline YAML::Node load_mapping(const std::string& text, const std::string& source,
                               const char* what) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    fail(source, std::string("is not valid YAML: ") + e.what());
  }
  if (root.IsNull()) return YAML::Node(YAML::NodeType::Map);
  if (!root.IsMap()) fail(source, std::string("is not ") + what + ": expected a mapping");
  return root;
}

/// The whole text of a file.
std::string read_file(const std::string& path);

}  // namespace conav::config::detail
