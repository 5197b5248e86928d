#pragma once

#include <cstdio>
#include <cstdlib>
#include <optional>

#include <CLI/CLI.hpp>

#include "clients/common/connection.h"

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

/// The flags every client that talks to conav-server has: --server, --tls-ca, --tls-cert,
/// --tls-key and --api-key (whose default is $CONAV_API_KEY, so keys stay off command lines).
inline void add_connection_flags(CLI::App& app, ConnectionOptions& o) {
  if (const char* key = std::getenv("CONAV_API_KEY")) o.api_key = key;
  app.add_option("--server", o.server, "conav-server address host:port")->capture_default_str();
  app.add_option("--tls-ca", o.tls_ca, "Use TLS; the CA (PEM) the server's certificate chains to")
      ->check(CLI::ExistingFile);
  app.add_option("--tls-cert", o.tls_cert, "This client's certificate (PEM), for mutual TLS")
      ->check(CLI::ExistingFile);
  app.add_option("--tls-key", o.tls_key, "This client's private key (PEM), for mutual TLS")
      ->check(CLI::ExistingFile);
  app.add_option("--api-key", o.api_key, "API key for server-wide calls (default $CONAV_API_KEY)");
}

}  // namespace conav::clients
