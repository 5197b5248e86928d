#include "server/app/metrics.h"

#include <atomic>
#include <mutex>

#include <CivetServer.h>
#include <prometheus/counter.h>
#include <prometheus/exposer.h>
#include <prometheus/gauge.h>
#include <prometheus/histogram.h>
#include <prometheus/registry.h>

namespace conav::app {
namespace {

// civetweb calls init_thread with no user pointer of ours, so the priority goes through a
// static: one Metrics per process, set before its threads start.
std::atomic<session::ThreadPriority> metrics_priority{session::ThreadPriority::kNormal};

void* init_metrics_thread(const mg_context*, int /*thread_type*/) {
  session::name_this_thread("conav-metrics");
  (void)session::set_this_thread_priority(metrics_priority.load());  // Best effort, as the page.
  return nullptr;
}

const CivetCallbacks* metrics_thread_callbacks(session::ThreadPriority priority) {
  metrics_priority.store(priority);
  static const CivetCallbacks callbacks = [] {
    CivetCallbacks c;
    c.init_thread = init_metrics_thread;
    return c;
  }();
  return &callbacks;
}

}  // namespace

struct Metrics::Impl {
  std::shared_ptr<prometheus::Registry> registry = std::make_shared<prometheus::Registry>();
  prometheus::Exposer exposer;
  prometheus::Gauge& sessions;
  prometheus::Counter& commands;
  prometheus::Histogram& compute;
  prometheus::Family<prometheus::Counter>& errors;
  prometheus::Histogram& planning;
  prometheus::Family<prometheus::Counter>& auth_failures;
  prometheus::Family<prometheus::Counter>& rejected;
  prometheus::Family<prometheus::Gauge>& resources;
  prometheus::Family<prometheus::Gauge>& store;
  prometheus::Family<prometheus::Gauge>& leases;
  std::mutex mutex;  // Family::Add is thread-safe; the histogram's Observe is too. Errors are rare.

  Impl(const std::string& listen, session::ThreadPriority priority)
      : exposer(listen, 2, metrics_thread_callbacks(priority)),
        sessions(prometheus::BuildGauge()
                     .Name("conav_sessions")
                     .Help("Sessions open")
                     .Register(*registry)
                     .Add({})),
        commands(prometheus::BuildCounter()
                     .Name("conav_pilot_commands_total")
                     .Help("Pilot commands answered")
                     .Register(*registry)
                     .Add({})),
        compute(prometheus::BuildHistogram()
                    .Name("conav_guidance_compute_microseconds")
                    .Help("Server time per pilot command")
                    .Register(*registry)
                    .Add({}, prometheus::Histogram::BucketBoundaries{1, 2, 5, 10, 20, 50, 100, 200,
                                                                     500, 1000})),
        errors(prometheus::BuildCounter()
                   .Name("conav_errors_total")
                   .Help("Calls that failed, by gRPC status code")
                   .Register(*registry)),
        planning(prometheus::BuildHistogram()
                     .Name("conav_planning_seconds")
                     .Help("Wall time to grow a tree")
                     .Register(*registry)
                     .Add({}, prometheus::Histogram::BucketBoundaries{0.05, 0.1, 0.2, 0.5, 1, 2, 5,
                                                                      10, 30})),
        auth_failures(prometheus::BuildCounter()
                          .Name("conav_auth_failures_total")
                          .Help("Calls refused for their credentials, by gRPC status code, and "
                                "whether the answer was held back (a client that keeps failing)")
                          .Register(*registry)),
        rejected(prometheus::BuildCounter()
                     .Name("conav_rejected_total")
                     .Help("Streamed pilot commands and robot states refused, by stream and reason")
                     .Register(*registry)),
        resources(prometheus::BuildGauge()
                      .Name("conav_resource")
                      .Help("What the server holds, by kind (its bounded resources)")
                      .Register(*registry)),
        store(prometheus::BuildGauge()
                  .Name("conav_store")
                  .Help("The session store's writer, by kind: lag_seconds (age of the oldest "
                        "change not yet written), last_batch_seconds, max_batch_seconds, failing "
                        "(0 or 1), and the totals batches, records, failures, "
                        "batch_seconds_total")
                  .Register(*registry)),
        leases(prometheus::BuildGauge()
                   .Name("conav_leases")
                   .Help("This replica's session leases (a shared store), by kind: held, and "
                         "the totals taken, refused (another replica held it), handed_over "
                         "(to a replica that asked), lost (not renewed in time)")
                   .Register(*registry)) {
    exposer.RegisterCollectable(registry);
  }
};

void Metrics::update(const session::SessionManager::Usage& u) {
  const std::lock_guard lock(impl_->mutex);
  impl_->sessions.Set(static_cast<double>(u.sessions));
  const std::pair<const char*, std::size_t> kinds[] = {{"watchers", u.watchers},
                                                       {"maps_uploaded", u.maps},
                                                       {"tree_cache_trees", u.trees.trees},
                                                       {"tree_cache_bytes", u.trees.bytes},
                                                       {"plans_in_progress", u.trees.planning},
                                                       {"planner_queue", u.planning_queue}};
  for (const auto& [kind, value] : kinds) {
    impl_->resources.Add({{"kind", kind}}).Set(static_cast<double>(value));
  }
}

void Metrics::update_leases(const session::LeaseKeeper::Stats& s) {
  const std::lock_guard lock(impl_->mutex);
  const std::pair<const char*, double> kinds[] = {
      {"held", static_cast<double>(s.held)},
      {"taken", static_cast<double>(s.taken)},
      {"refused", static_cast<double>(s.refused)},
      {"handed_over", static_cast<double>(s.handed_over)},
      {"lost", static_cast<double>(s.lost)}};
  for (const auto& [kind, value] : kinds) impl_->leases.Add({{"kind", kind}}).Set(value);
}

void Metrics::update_foxglove(std::size_t clients, std::uint64_t dropped) {
  const std::lock_guard lock(impl_->mutex);
  impl_->resources.Add({{"kind", "foxglove_clients"}}).Set(static_cast<double>(clients));
  impl_->resources.Add({{"kind", "foxglove_dropped"}}).Set(static_cast<double>(dropped));
}

void Metrics::update_store(const session::StoreWriter::Stats& s) {
  const std::lock_guard lock(impl_->mutex);
  const std::pair<const char*, double> kinds[] = {{"lag_seconds", s.lag_s},
                                                  {"last_batch_seconds", s.last_batch_s},
                                                  {"batch_seconds_total", s.total_batch_s},
                                                  {"max_batch_seconds", s.max_batch_s},
                                                  {"failing", s.failing ? 1.0 : 0.0},
                                                  {"batches", static_cast<double>(s.batches)},
                                                  {"records", static_cast<double>(s.records)},
                                                  {"failures", static_cast<double>(s.failures)}};
  for (const auto& [kind, value] : kinds) impl_->store.Add({{"kind", kind}}).Set(value);
}

Metrics::Metrics(const std::string& listen, session::ThreadPriority priority)
    : impl_(std::make_unique<Impl>(listen, priority)) {}
Metrics::~Metrics() = default;

service::ServiceHooks Metrics::hooks() {
  Impl* m = impl_.get();
  service::ServiceHooks h;
  h.on_pilot_command = [m](double us) {
    m->commands.Increment();
    m->compute.Observe(us);
  };
  h.on_error = [m](grpc::StatusCode code) {
    const std::lock_guard lock(m->mutex);
    m->errors.Add({{"code", std::to_string(static_cast<int>(code))}}).Increment();
  };
  h.on_sessions = [m](std::size_t n) { m->sessions.Set(static_cast<double>(n)); };
  h.on_plan = [m](double seconds, bool) { m->planning.Observe(seconds); };
  h.on_rejected = [m](std::string_view stream, std::string_view reason) {
    const std::lock_guard lock(m->mutex);
    m->rejected.Add({{"stream", std::string(stream)}, {"reason", std::string(reason)}}).Increment();
  };
  h.on_auth_failure = [m](grpc::StatusCode code, bool throttled) {
    const std::lock_guard lock(m->mutex);
    m->auth_failures
        .Add({{"code", std::to_string(static_cast<int>(code))},
              {"throttled", throttled ? "true" : "false"}})
        .Increment();
  };
  return h;
}

}  // namespace conav::app
