#include "server/app/server_flags.h"

#include <stdexcept>

#include "server/app/replica_header.h"

namespace conav::app {

void add_server_flags(CLI::App& app, ServerFlags& f) {
  app.add_option("--config", f.config_file, "Server config (YAML); see deploy/server.yaml")
      ->check(CLI::ExistingFile);
  app.add_option("--listen", f.listen, "gRPC address host:port (port 0: any free port)");
  app.add_option("--metrics-listen", f.metrics_listen, "Prometheus address host:port; 'off': none");
  app.add_option("--http-listen", f.http_listen,
                 "Operator page address host:port (port 0: any free port); 'off': none");
  app.add_option("--foxglove-listen", f.foxglove_listen,
                 "Foxglove WebSocket address host:port (port 0: any free port); 'off': none");
  app.add_option("--store", f.store_url,
                 "Session store: sqlite:///PATH or postgresql://USER@HOST:PORT/DB; 'memory': none");
}

ServerConfig resolve_config(const ServerFlags& f) {
  ServerConfig c =
      f.config_file.empty() ? default_server_config() : load_server_config(f.config_file);
  if (!f.listen.empty()) c.listen = f.listen;
  if (!f.metrics_listen.empty())
    c.metrics_listen = f.metrics_listen == "off" ? "" : f.metrics_listen;
  if (!f.store_url.empty()) c.store = f.store_url == "memory" ? "" : f.store_url;
  if (!f.http_listen.empty()) c.http_listen = f.http_listen == "off" ? "" : f.http_listen;
  if (!f.foxglove_listen.empty()) {
    c.foxglove_listen = f.foxglove_listen == "off" ? "" : f.foxglove_listen;
  }
  if (c.params.replica_name.empty()) c.params.replica_name = host_name();
  if (const std::string why = insecure_reason(c); !why.empty()) throw std::invalid_argument(why);
  return c;
}

}  // namespace conav::app
