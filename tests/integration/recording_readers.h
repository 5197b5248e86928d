#pragma once

#include <string>

#include <nlohmann/json.hpp>

namespace conav::testing {

/// tests/browser, where the Node scripts and their npm packages (deploy/install-deps.sh) are.
extern const std::string kBrowserDir;

/// Where `node` is (ChildProcess runs a path, not a shell's command).
std::string node_path();

/// `node SCRIPT ARGS` in tests/browser, its stdout as JSON; a failure of the test (and an
/// empty object) when it exits non-zero.
nlohmann::json node(const std::string& script, const std::string& args);

/// `conav-ctl --json replay FILE` once the recorder has finished the file (a closed
/// session's is, within its tick): its summary, or a failure of the test after 5 s.
nlohmann::json replay_when_complete(const std::string& ctl, const std::string& file);

}  // namespace conav::testing
