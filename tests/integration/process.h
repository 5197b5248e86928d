#pragma once

#include <string>

namespace conav::testing {

/// What a finished process left behind.
struct ProcessResult {
  int exit_code = -1;  ///< -1 when it did not exit normally (a signal, a crash).
  std::string out;
  std::string err;
};

/// Runs `command` through /bin/sh and waits for it, capturing stdout and stderr.
ProcessResult run_process(const std::string& command);

/// A fresh file path under the test's temporary directory.
std::string temp_path(const std::string& name);

/// Reads a whole file ("" when missing).
std::string read_text(const std::string& path);

}  // namespace conav::testing
