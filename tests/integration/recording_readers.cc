#include "tests/integration/recording_readers.h"

#include <chrono>
#include <thread>

#include <gtest/gtest.h>

#include "tests/integration/process.h"

namespace conav::testing {

const std::string kBrowserDir = std::string(CONAV_SOURCE_DIR) + "/tests/browser";

std::string node_path() {
  std::string p = run_process("command -v node").out;
  while (!p.empty() && (p.back() == '\n' || p.back() == ' ')) p.pop_back();
  return p;
}

nlohmann::json node(const std::string& script, const std::string& args) {
  const ProcessResult r = run_process("cd " + kBrowserDir + " && node " + script + " " + args);
  if (r.exit_code != 0) {
    ADD_FAILURE() << script << " exited " << r.exit_code << ": " << r.err << r.out;
    return nlohmann::json::object();
  }
  return nlohmann::json::parse(r.out);
}

nlohmann::json replay_when_complete(const std::string& ctl, const std::string& file) {
  nlohmann::json replayed;
  for (int i = 0; i < 50; ++i) {
    const ProcessResult r = run_process(ctl + " --json replay " + file);
    if (r.exit_code != 0) {
      ADD_FAILURE() << "conav-ctl replay " << file << ": " << r.err;
      return nlohmann::json::object();
    }
    if ((replayed = nlohmann::json::parse(r.out))["complete"].get<bool>()) return replayed;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  ADD_FAILURE() << file << " was not finished: " << replayed.dump();
  return replayed;
}

}  // namespace conav::testing
