#include "server/app/server_runtime.h"

#include <malloc.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <stdexcept>

#include <grpcpp/ext/proto_server_reflection_plugin.h>
#include <grpcpp/health_check_service_interface.h>
#include <spdlog/spdlog.h>

#include "server/app/replica_header.h"
#include "server/store/open_store.h"

namespace conav::app {
namespace {

/// A component's line to the log, at error level when it says something went wrong.
std::function<void(const std::string&, bool)> log_as(std::string component) {
  return [component = std::move(component)](const std::string& line, bool error) {
    if (error) {
      spdlog::error("{}: {}", component, line);
    } else {
      spdlog::info("{}: {}", component, line);
    }
  };
}

}  // namespace

ServerRuntime::ServerRuntime(ServerConfig config) : config_(std::move(config)) {
  session::ApiKeys keys = config_.auth.api_keys_file.empty()
                              ? session::ApiKeys::open()
                              : session::ApiKeys::load(config_.auth.api_keys_file);
  const std::shared_ptr<grpc::ServerCredentials> credentials = server_credentials(config_.tls);
  // Validated with the config: what is not a stream runs at this (docs/threading.md).
  const session::ThreadPriority background =
      *session::parse_thread_priority(config_.params.background_priority);
  if (!config_.metrics_listen.empty()) {
    metrics_ = std::make_unique<Metrics>(config_.metrics_listen, background);
  }
  if (!config_.store.empty()) {
    try {
      store_ = store::open_store(config_.store);
    } catch (const std::exception& e) {
      throw std::runtime_error("store: " + std::string(e.what()));
    }
  }
  manager_ = std::make_unique<session::SessionManager>(config_.params, clock_, std::move(keys));
  // Said after the "listening on" line, which stays the first line for people and scripts.
  std::vector<std::string> notes;
  if (store_) {
    try {
      const session::SessionManager::Restored r = manager_->use_store(*store_, log_as("store"));
      notes.push_back(
          fmt::format("store {} (schema {}): {} session(s) and {} map(s) taken up, {} expired",
                      store_->describe(), store_->schema_version(), r.sessions, r.maps, r.expired));
      for (const std::string& why : r.skipped) notes.push_back("store: skipped " + why);
    } catch (const std::exception& e) {
      throw std::runtime_error("store " + store_->describe() + ": " + e.what());
    }
  } else {
    notes.push_back("no store: sessions live in this process only");
  }
  notes.push_back(
      fmt::format("threads: {} planner(s) at {} priority, recorder, store writer, page and "
                  "metrics at {} (docs/threading.md)",
                  config_.params.planner_threads, config_.params.planner_priority,
                  config_.params.background_priority));
  service::ServiceHooks hooks = metrics_ ? metrics_->hooks() : service::ServiceHooks{};
  if (!config_.recording.dir.empty()) {
    recording::Recorder::Options o;
    o.dir = config_.recording.dir;
    o.all_sessions = config_.recording.all_sessions;
    o.snapshot_hz = config_.recording.snapshot_hz;
    o.camera_fps = config_.recording.camera_fps;
    o.max_file_bytes = static_cast<std::uint64_t>(config_.recording.max_file_mb * 1e6);
    o.priority = background;
    o.format.profile = mcap::profile_named(config_.recording.profile);
    o.format.cmd_vel_stamped = config_.recording.cmd_vel_type == "twist-stamped";
    recorder_ = std::make_unique<recording::Recorder>(o, *manager_, clock_, log_as("recording"));
    recorder_->start();
  }
  if (!config_.foxglove_listen.empty()) {
    foxglove_ws::FoxgloveServer::Options f;
    f.listen = config_.foxglove_listen;
    f.priority = background;
    f.name = "conav-server " + config_.params.replica_name;
    try {
      foxglove_ = std::make_unique<foxglove_ws::FoxgloveServer>(f, *manager_);
    } catch (const std::exception& e) {
      throw std::runtime_error("Foxglove endpoint: " + std::string(e.what()));
    }
  }
  // The streams' exchanges go to the recorder and the Foxglove endpoint, when they are on.
  recording::Recorder* r = recorder_.get();
  foxglove_ws::FoxgloveServer* fox = foxglove_.get();
  if (r || fox) {
    hooks.on_pilot_exchange = [r, fox](const auto& s, const auto& c, const auto& g) {
      if (r) r->on_pilot(s, c, g);
      if (fox) fox->on_pilot(s, c, g);
    };
  }
  if (r) {
    hooks.on_robot_exchange = [r](const auto& s, const auto& st, const auto& d) {
      r->on_robot(s, st, d);
    };
  }
  if (r || fox) {
    hooks.on_scan = [r, fox](const auto& s, const auto& scan) {
      if (r) r->on_scan(s, scan);
      if (fox) fox->on_scan(s, scan);
    };
  }
  // The operator page shows each session's camera beside its map.
  std::shared_ptr<http::LatestCameras> cameras;
  if (!config_.http_listen.empty()) cameras = std::make_shared<http::LatestCameras>();
  if (r || fox || cameras) {
    hooks.on_camera = [r, fox, cameras](const auto& s, const auto& frame) {
      if (r) r->on_camera(s, frame);
      if (fox) fox->on_camera(s, frame);
      if (cameras) cameras->put(s.id(), frame.data(), frame.image_stamp_s());
    };
  }
  service_ = std::make_unique<service::CoNavService>(
      *manager_, hooks, service::ServiceOptions{config_.auth.trusted_proxies, throttle_});
  grpc::EnableDefaultHealthCheckService(true);
  grpc::reflection::InitProtoReflectionServerBuilderPlugin();
  grpc::ServerBuilder builder;
  builder.AddListeningPort(config_.listen, credentials, &port_);
  builder.RegisterService(service_.get());
  builder.experimental().SetInterceptorCreators(replica_header(config_.params.replica_name));
  server_ = builder.BuildAndStart();
  if (!server_ || port_ == 0) throw std::runtime_error("cannot listen on " + config_.listen);
  // The whole server ("") and the API by name, as load balancers and Kubernetes ask for it.
  if (auto* health = server_->GetHealthCheckService()) {
    health->SetServingStatus(v1::CoNav::service_full_name(), true);
  }
  const std::string host = config_.listen.substr(0, config_.listen.rfind(':'));
  // One line for people and scripts: the address actually bound.
  std::printf("conav-server: listening on %s:%d\n", host.c_str(), port_);
  if (!config_.http_listen.empty()) {
    http::OperatorHttp::Options page;
    page.listen = config_.http_listen;
    page.trusted_proxies = config_.auth.trusted_proxies;
    page.throttle = throttle_;
    page.priority = background;
    page.cameras = cameras;
    try {
      page_ = std::make_unique<http::OperatorHttp>(page, *manager_);
    } catch (const std::exception& e) {
      std::fflush(stdout);
      throw std::runtime_error("operator page: " + std::string(e.what()));
    }
    const std::string page_host = config_.http_listen.substr(0, config_.http_listen.rfind(':'));
    // The second line, only with a page: where to point a browser.
    std::printf("conav-server: operator page on http://%s:%d/\n", page_host.c_str(), page_->port());
  }
  if (foxglove_) {
    const std::string fox_host =
        config_.foxglove_listen.substr(0, config_.foxglove_listen.rfind(':'));
    // Then, only with the endpoint: the connection string for Foxglove.
    std::printf("conav-server: Foxglove WebSocket on ws://%s:%d\n", fox_host.c_str(),
                foxglove_->port());
  }
  std::fflush(stdout);
  spdlog::info("replica {} serving gRPC on {}:{} ({}{}); metrics on {}",
               config_.params.replica_name, host, port_,
               config_.tls.enabled() ? "TLS" : "plaintext",
               config_.tls.client_ca.empty() ? "" : ", client certificates required",
               config_.metrics_listen.empty() ? "(off)" : config_.metrics_listen);
  for (const std::string& note : notes) spdlog::info("{}", note);
  if (recorder_) {
    spdlog::info("recording {} to {}",
                 config_.recording.all_sessions ? "every session" : "sessions created with record",
                 config_.recording.dir);
  }
  if (config_.auth.api_keys_file.empty()) {
    spdlog::warn("no auth.api_keys_file: server-wide calls need no API key");
  }
}

ServerRuntime::~ServerRuntime() { stop(); }

void ServerRuntime::housekeeping() {
  if (const std::size_t n = service_->expire_idle_sessions()) {
    spdlog::info("{} idle session(s) expired", n);
  }
  manager_->trim_trees();
  const session::SessionManager::Usage usage = manager_->usage();
  give_back_memory(usage.trees.bytes);
  if (metrics_) metrics_->update(usage);
  if (metrics_ && foxglove_) metrics_->update_foxglove(foxglove_->clients(), foxglove_->dropped());
  if (const auto leases = manager_->lease_stats()) {
    if (metrics_) metrics_->update_leases(*leases);
  }
  if (const auto stats = manager_->store_stats()) {
    if (metrics_) metrics_->update_store(*stats);
    // Once a second at most: the writer's own line says when it fails and recovers.
    if (stats->lag_s > 1.0) spdlog::warn("store: changes {:.1f} s behind", stats->lag_s);
  }
}

void ServerRuntime::give_back_memory(std::size_t tree_bytes) {
  // Trees are grown on the planner threads' malloc arenas and freed when evicted; glibc keeps
  // much of what it freed (165 MB after 200 sessions of 2,000-node trees closed and the cache
  // fell to its 256 MB: 462 MB resident, 300 MB once trimmed), so once the cache has shrunk by
  // a lot the free pages go back.
  constexpr std::size_t kWorthIt = 16u << 20;
  if (tree_bytes + kWorthIt > tree_bytes_high_) {
    tree_bytes_high_ = std::max(tree_bytes_high_, tree_bytes);
    return;
  }
  tree_bytes_high_ = tree_bytes;
#ifdef __GLIBC__
  const auto start = std::chrono::steady_clock::now();
  malloc_trim(0);
  spdlog::info(
      "memory of dropped trees given back to the system in {:.1f} ms",
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
#endif
}

void ServerRuntime::stop() {
  if (stopped_ || !server_) return;
  stopped_ = true;
  if (auto* health = server_->GetHealthCheckService()) health->SetServingStatus(false);
  page_.reset();  // No page reads sessions while they close.
  service_->begin_shutdown();
  server_->Shutdown(std::chrono::system_clock::now() + std::chrono::seconds(2));
}

}  // namespace conav::app
