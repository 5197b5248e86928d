#pragma once

#include <memory>
#include <string>
#include <vector>

#include <grpcpp/security/server_credentials.h>

#include "server/session/session_manager.h"

namespace conav::app {

/// TLS for the gRPC port: a certificate and key (PEM files), and optionally the CA whose
/// certificates clients must then present (mutual TLS).
struct TlsConfig {
  std::string cert;
  std::string key;
  std::string client_ca;
  bool enabled() const { return !cert.empty(); }
};

/// Who may call: the API keys file (see session::ApiKeys; empty: server-wide calls are
/// open), and the proxies whose x-forwarded-for names the real client.
struct AuthConfig {
  std::string api_keys_file;
  std::vector<std::string> trusted_proxies;
};

/// Recordings (server/recording/recorder.h): off while `dir` is empty.
struct RecordingConfig {
  std::string dir;
  bool all_sessions = false;  ///< Else only sessions created with `record`.
  double snapshot_hz = 20.0;
  double camera_fps = 5.0;             ///< The robot's camera frames kept a second, (0, 30].
  double max_file_mb = 0.0;            ///< A recording stops past this size; 0: no limit.
  std::string profile = "conav";       ///< conav (protobuf) or ros2 (what rosbag2 writes).
  std::string cmd_vel_type = "twist";  ///< ros2: /cmd_vel as twist or twist-stamped.
};

template <class R, class F>
void visit_recording(R& r, F&& f) {
  f("dir", r.dir);
  f("all_sessions", r.all_sessions);
  f("snapshot_hz", r.snapshot_hz);
  f("camera_fps", r.camera_fps);
  f("max_file_mb", r.max_file_mb);
  f("profile", r.profile);
  f("cmd_vel_type", r.cmd_vel_type);
}

/// conav-server's settings (deploy/server.yaml documents each):
///   listen, metrics_listen (empty: no metrics), http_listen (empty: no operator page),
///   foxglove_listen (empty: no Foxglove endpoint),
///   log_level (trace|debug|info|warn|error), recording: {dir, all_sessions, snapshot_hz,
///   camera_fps, max_file_mb, profile, cmd_vel_type},
///   store (empty: sessions in memory only),
///   insecure (plaintext or open calls on a non-loopback address), tls: {cert, key,
///   client_ca}, auth: {api_keys_file, trusted_proxies},
///   server: {planner_threads, planner_priority, background_priority, pilot_timeout_s,
///   max_sessions, max_tree_nodes, max_maps_per_key}, planner: {...}, guidance: {...} (the keys of
///   deploy/study.yaml's sections).
struct ServerConfig {
  std::string listen = "127.0.0.1:50051";
  std::string metrics_listen = "127.0.0.1:9464";
  std::string http_listen;  ///< The operator page; off unless set.
  /// The live Foxglove WebSocket endpoint; off unless set. Loopback unless insecure: the
  /// protocol has no credentials.
  std::string foxglove_listen;
  RecordingConfig recording;
  std::string log_level = "info";
  bool insecure = false;
  /// Where sessions outlive the process: sqlite://PATH or postgresql://USER@HOST:PORT/DB
  /// (server/store/open_store.h); empty (the default): in memory only.
  std::string store;
  TlsConfig tls;
  AuthConfig auth;
  session::ServerParams params;
};

/// The `server` section's keys.
template <class P, class F>
void visit_server_params(P& p, F&& f) {
  f("planner_threads", p.planner_threads);
  f("planner_priority", p.planner_priority);
  f("background_priority", p.background_priority);
  f("pilot_timeout_s", p.pilot_timeout_s);
  f("robot_timeout_s", p.robot_timeout_s);
  f("max_prediction_s", p.max_prediction_s);
  f("max_sessions", p.max_sessions);
  f("max_tree_nodes", p.max_tree_nodes);
  f("max_maps_per_key", p.max_maps_per_key);
  f("session_idle_ttl_s", p.session_idle_ttl_s);
  f("tree_cache_mb", p.tree_cache_mb);
  f("max_queued_plans", p.max_queued_plans);
  f("max_sessions_per_key", p.max_sessions_per_key);
  f("max_watchers_per_session", p.max_watchers_per_session);
  f("max_watchers", p.max_watchers);
  f("lease_s", p.lease_s);
  f("replica_name", p.replica_name);
}

/// True for 127.0.0.0/8, ::1 and localhost: the only hosts the server serves without TLS and
/// API keys unless `insecure: true`.
bool is_loopback_address(const std::string& host_port);
/// gRPC's server credentials for `tls`: SSL (and client certificates verified against
/// tls.client_ca when set), or plaintext when TLS is off.
/// @throws std::invalid_argument naming a file that cannot be read.
std::shared_ptr<grpc::ServerCredentials> server_credentials(const TlsConfig& tls);

/// Why this config may not serve as it stands (empty: it may): plaintext, or open server-wide
/// calls, on a non-loopback address without `insecure: true`.
std::string insecure_reason(const ServerConfig& config);

/// The defaults: the tuned planner and guidance constants (guidance::tuned_defaults(), the
/// study's too), 2,000-node trees.
ServerConfig default_server_config();

/// @throws std::invalid_argument "SOURCE: what is wrong" for unknown keys, mistyped or
///   out-of-range values.
ServerConfig parse_server_config(const std::string& text, const std::string& source);
ServerConfig load_server_config(const std::string& path);

}  // namespace conav::app
