#pragma once

#include <memory>
#include <string>
#include <vector>

#include <grpcpp/grpcpp.h>

#include "server/app/metrics.h"
#include "server/app/server_config.h"
#include "server/foxglove/foxglove_server.h"
#include "server/http/operator_http.h"
#include "server/recording/recorder.h"
#include "server/service/conav_service.h"
#include "server/session/auth_throttle.h"
#include "server/session/clock.h"
#include "server/session/session_manager.h"
#include "server/session/session_store.h"

namespace conav::app {

/// conav-server's running parts, built in order and torn down in reverse: metrics, the store,
/// the session manager (taking the store's sessions up), the recorder, the gRPC service and
/// server (health, reflection, x-conav-replica), the operator page. All that the server's
/// main does between its command line and its signal.
class ServerRuntime {
 public:
  /// Starts everything and says so: "conav-server: listening on HOST:PORT" first on stdout
  /// (and "conav-server: operator page on URL" with a page), the rest through spdlog.
  /// @throws std::runtime_error with the line to print after "conav-server: error: " (a store
  ///   that cannot be opened or read, an address that cannot be bound, ...).
  explicit ServerRuntime(ServerConfig config);
  /// Stops (stop()) if not stopped yet.
  ~ServerRuntime();
  ServerRuntime(const ServerRuntime&) = delete;
  ServerRuntime& operator=(const ServerRuntime&) = delete;

  int port() const { return port_; }
  /// The operator page's port; 0 without a page.
  int page_port() const { return page_ ? page_->port() : 0; }
  session::SessionManager& manager() { return *manager_; }
  /// Once a second: expires the sessions idle past their time, drops cached trees over
  /// tree_cache_mb that closed sessions let go of (and gives their memory back), updates the
  /// metrics, and warns when the store is more than a second behind.
  void housekeeping();
  /// The answer to a signal: not serving (health), the page closed, robots stopped and
  /// streams ended, the server shut down within 2 s.
  void stop();

 private:
  ServerConfig config_;
  std::unique_ptr<Metrics> metrics_;
  std::unique_ptr<session::SessionStore> store_;
  session::SteadyClock clock_;
  /// After the store: destroyed first, its writer's last flush included.
  std::unique_ptr<session::SessionManager> manager_;
  /// Before the service: the service's streams use it until they end.
  std::unique_ptr<recording::Recorder> recorder_;
  /// Before the service too: the streams hand it their exchanges.
  std::unique_ptr<foxglove_ws::FoxgloveServer> foxglove_;
  /// One for every door: a client guessing over gRPC is slow on the page too.
  std::shared_ptr<session::AuthThrottle> throttle_ = std::make_shared<session::AuthThrottle>();
  std::unique_ptr<service::CoNavService> service_;
  std::unique_ptr<grpc::Server> server_;
  std::unique_ptr<http::OperatorHttp> page_;
  int port_ = 0;
  void give_back_memory(std::size_t tree_bytes);  // malloc_trim once the cache shrank a lot.
  bool stopped_ = false;
  std::size_t tree_bytes_high_ = 0;  // The cache's bytes since memory was last given back.
};

}  // namespace conav::app
