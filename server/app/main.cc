// conav-server: maps, sessions and RRT* trees; guidance over gRPC.
#include <csignal>
#include <cstdio>
#include <memory>
#include <optional>

#include <grpcpp/ext/proto_server_reflection_plugin.h>
#include <grpcpp/grpcpp.h>
#include <grpcpp/health_check_service_interface.h>
#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>

#include "server/app/metrics.h"
#include "server/app/replica_header.h"
#include "server/app/server_config.h"
#include "server/core/planning/plan_tree.h"
#include "server/http/operator_http.h"
#include "server/recording/recorder.h"
#include "server/service/conav_service.h"
#include "server/session/clock.h"
#include "server/store/open_store.h"

int main(int argc, char** argv) {
  CLI::App cli{"conav-server: planning and haptic guidance for human-robot co-navigation"};
  std::string config_file, listen, metrics_listen, store_url, http_listen;
  cli.add_option("--config", config_file, "Server config (YAML); see deploy/server.yaml")
      ->check(CLI::ExistingFile);
  cli.add_option("--listen", listen, "gRPC address host:port (port 0: any free port)");
  cli.add_option("--metrics-listen", metrics_listen, "Prometheus address host:port; 'off': none");
  cli.add_option("--http-listen", http_listen,
                 "Operator page address host:port (port 0: any free port); 'off': none");
  cli.add_option("--store", store_url,
                 "Session store: sqlite:///PATH or postgresql://USER@HOST:PORT/DB; 'memory': none");
  try {
    cli.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return cli.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "conav-server: error: %s (see --help)\n", e.what());
    return 2;
  }

  // Signals are taken by sigwait below, on this thread only: block them before any thread.
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);

  conav::app::ServerConfig config;
  std::unique_ptr<conav::app::Metrics> metrics;
  conav::session::ApiKeys keys;
  std::shared_ptr<grpc::ServerCredentials> credentials;
  try {
    config = config_file.empty() ? conav::app::default_server_config()
                                 : conav::app::load_server_config(config_file);
    if (!listen.empty()) config.listen = listen;
    if (!metrics_listen.empty())
      config.metrics_listen = metrics_listen == "off" ? "" : metrics_listen;
    if (!store_url.empty()) config.store = store_url == "memory" ? "" : store_url;
    if (!http_listen.empty()) config.http_listen = http_listen == "off" ? "" : http_listen;
    if (config.params.replica_name.empty()) config.params.replica_name = conav::app::host_name();
    spdlog::set_level(spdlog::level::from_str(config.log_level));
    if (const std::string why = conav::app::insecure_reason(config); !why.empty()) {
      throw std::invalid_argument(why);
    }
    keys = config.auth.api_keys_file.empty()
               ? conav::session::ApiKeys::open()
               : conav::session::ApiKeys::load(config.auth.api_keys_file);
    credentials = conav::app::server_credentials(config.tls);
    if (!config.metrics_listen.empty()) {
      metrics = std::make_unique<conav::app::Metrics>(config.metrics_listen);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "conav-server: error: %s\n", e.what());
    return 2;
  }
  conav::planning::silence_planner_info_logs();

  std::unique_ptr<conav::session::SessionStore> store;
  if (!config.store.empty()) {
    try {
      store = conav::store::open_store(config.store);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "conav-server: error: store: %s\n", e.what());
      return 2;
    }
  }
  conav::session::SteadyClock clock;
  // Declared after the store: destroyed first, its writer's last flush included.
  conav::session::SessionManager manager(config.params, clock, std::move(keys));
  // Said after the "listening on" line, which stays the first line for people and scripts.
  std::vector<std::string> store_notes;
  if (store) {
    try {
      const conav::session::SessionManager::Restored r =
          manager.use_store(*store, [](const std::string& line, bool error) {
            if (error) {
              spdlog::error("store: {}", line);
            } else {
              spdlog::info("store: {}", line);
            }
          });
      store_notes.push_back(
          fmt::format("store {} (schema {}): {} session(s) and {} map(s) taken up, {} expired",
                      store->describe(), store->schema_version(), r.sessions, r.maps, r.expired));
      for (const std::string& why : r.skipped) store_notes.push_back("store: skipped " + why);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "conav-server: error: store %s: %s\n", store->describe().c_str(),
                   e.what());
      return 2;
    }
  } else {
    store_notes.push_back("no store: sessions live in this process only");
  }
  conav::service::ServiceHooks hooks = metrics ? metrics->hooks() : conav::service::ServiceHooks{};
  // Declared before the service: the service's streams use it until they end.
  std::unique_ptr<conav::recording::Recorder> recorder;
  if (!config.recording.dir.empty()) {
    try {
      conav::recording::Recorder::Options o;
      o.dir = config.recording.dir;
      o.all_sessions = config.recording.all_sessions;
      o.snapshot_hz = config.recording.snapshot_hz;
      o.max_file_bytes = static_cast<std::uint64_t>(config.recording.max_file_mb * 1e6);
      recorder = std::make_unique<conav::recording::Recorder>(
          o, manager, [](const std::string& line, bool error) {
            if (error) {
              spdlog::error("recording: {}", line);
            } else {
              spdlog::info("recording: {}", line);
            }
          });
    } catch (const std::exception& e) {
      std::fprintf(stderr, "conav-server: error: %s\n", e.what());
      return 2;
    }
    conav::recording::Recorder* r = recorder.get();
    hooks.on_pilot_exchange = [r](const auto& s, const auto& c, const auto& g) {
      r->on_pilot(s, c, g);
    };
    hooks.on_robot_exchange = [r](const auto& s, const auto& st, const auto& d) {
      r->on_robot(s, st, d);
    };
  }
  conav::service::CoNavService service(manager, hooks, {config.auth.trusted_proxies});
  grpc::EnableDefaultHealthCheckService(true);
  grpc::reflection::InitProtoReflectionServerBuilderPlugin();
  grpc::ServerBuilder builder;
  int port = 0;
  builder.AddListeningPort(config.listen, credentials, &port);
  builder.RegisterService(&service);
  builder.experimental().SetInterceptorCreators(
      conav::app::replica_header(config.params.replica_name));
  std::unique_ptr<grpc::Server> server = builder.BuildAndStart();
  if (!server || port == 0) {
    std::fprintf(stderr, "conav-server: error: cannot listen on %s\n", config.listen.c_str());
    return 2;
  }
  // The whole server ("") and the API by name, as load balancers and Kubernetes ask for it.
  if (auto* health = server->GetHealthCheckService()) {
    health->SetServingStatus(conav::v1::CoNav::service_full_name(), true);
  }
  const std::string host = config.listen.substr(0, config.listen.rfind(':'));
  // One line for people and scripts: the address actually bound.
  std::printf("conav-server: listening on %s:%d\n", host.c_str(), port);
  std::unique_ptr<conav::http::OperatorHttp> page;
  if (!config.http_listen.empty()) {
    try {
      page = std::make_unique<conav::http::OperatorHttp>(
          conav::http::OperatorHttp::Options{config.http_listen}, manager);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "conav-server: error: operator page: %s\n", e.what());
      return 2;
    }
    const std::string page_host = config.http_listen.substr(0, config.http_listen.rfind(':'));
    // The second line, only with a page: where to point a browser.
    std::printf("conav-server: operator page on http://%s:%d/\n", page_host.c_str(), page->port());
  }
  std::fflush(stdout);
  spdlog::info("replica {} serving gRPC on {}:{} ({}{}); metrics on {}", config.params.replica_name,
               host, port, config.tls.enabled() ? "TLS" : "plaintext",
               config.tls.client_ca.empty() ? "" : ", client certificates required",
               config.metrics_listen.empty() ? "(off)" : config.metrics_listen);
  for (const std::string& note : store_notes) spdlog::info("{}", note);
  if (recorder) {
    spdlog::info("recording {} to {}",
                 config.recording.all_sessions ? "every session" : "sessions created with record",
                 config.recording.dir);
  }
  if (config.auth.api_keys_file.empty()) {
    spdlog::warn("no auth.api_keys_file: server-wide calls need no API key");
  }

  // This thread waits for a signal, and once a second ends the sessions idle past their time.
  int sig = -1;
  const timespec second{1, 0};
  while ((sig = sigtimedwait(&signals, nullptr, &second)) < 0) {
    if (const std::size_t n = service.expire_idle_sessions()) {
      spdlog::info("{} idle session(s) expired", n);
    }
    if (metrics) metrics->update(manager.usage());
    if (const auto stats = manager.store_stats()) {
      if (metrics) metrics->update_store(*stats);
      // Once a second at most: the writer's own line says when it fails and recovers.
      if (stats->lag_s > 1.0) spdlog::warn("store: changes {:.1f} s behind", stats->lag_s);
    }
  }
  spdlog::info("signal {}: stopping robots, ending streams", sig);
  if (auto* health = server->GetHealthCheckService()) health->SetServingStatus(false);
  page.reset();  // No page reads sessions while they close.
  service.begin_shutdown();
  server->Shutdown(std::chrono::system_clock::now() + std::chrono::seconds(2));
  spdlog::info("stopped");
  return 0;
}
