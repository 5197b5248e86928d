#pragma once

#include <memory>
#include <string>

#include "server/service/conav_service.h"
#include "server/session/thread_priority.h"

namespace conav::app {

/// Prometheus metrics over HTTP (prometheus-cpp): conav_sessions, conav_pilot_commands_total,
/// conav_guidance_compute_microseconds (histogram), conav_errors_total{code},
/// conav_planning_seconds (histogram), conav_auth_failures_total{code,throttled},
/// conav_rejected_total{stream,reason}, conav_resource{kind} (see update()), conav_store{kind}
/// (see update_store()).
class Metrics {
 public:
  /// Serves /metrics on `listen` (host:port) from threads named conav-metrics at `priority`
  /// (a scrape yields to the streams: docs/threading.md).
  /// @throws std::exception when the address cannot be bound.
  explicit Metrics(const std::string& listen,
                   session::ThreadPriority priority = session::ThreadPriority::kNormal);
  ~Metrics();

  /// Hooks that feed the metrics from the service.
  service::ServiceHooks hooks();
  /// Sets the resource gauges: conav_sessions, conav_watchers, conav_maps_uploaded,
  /// conav_tree_cache_trees, conav_tree_cache_bytes, conav_plans_in_progress,
  /// conav_planner_queue.
  void update(const session::SessionManager::Usage& usage);
  /// Sets conav_resource{kind="foxglove_clients"} and {kind="foxglove_dropped"}: the
  /// Foxglove endpoint's clients and the messages its slow clients' queues dropped.
  void update_foxglove(std::size_t clients, std::uint64_t dropped);
  /// Sets conav_store{kind} from the store writer's figures.
  void update_store(const session::StoreWriter::Stats& stats);
  void update_leases(const session::LeaseKeeper::Stats& stats);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace conav::app
