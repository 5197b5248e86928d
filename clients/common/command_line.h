#pragma once

#include <cstdio>
#include <optional>

#include <CLI/CLI.hpp>

namespace conav::clients {

/// Parses the command line the way every conav client does: --help prints help (exit 0); a
/// bad flag is one line on stderr, "PROGRAM: error: ... (see --help)" (exit 2). Returns the
/// exit code to return now, or nothing when the program should go on.
inline std::optional<int> parse_command_line(CLI::App& app, int argc, char** argv,
                                             const char* program) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "%s: error: %s (see --help)\n", program, e.what());
    return 2;
  }
  return std::nullopt;
}

}  // namespace conav::clients
