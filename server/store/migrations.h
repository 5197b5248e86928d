#pragma once

#include <string>
#include <vector>

namespace conav::store {

/// The stores' schema, as numbered steps: step N takes a store from version N-1 to N. Both
/// back ends run the same SQL (kept to what SQLite and PostgreSQL both take), each step in
/// the transaction that records its number in conav_schema, so a store is at one version or
/// the next, never between. A step, once released, never changes: a change is a new step.
struct Migration {
  int version;
  std::vector<std::string> statements;
};
const std::vector<Migration>& migrations();
/// The newest version: what a store opened by this server is at.
int latest_schema_version();

}  // namespace conav::store
