#include "server/app/server_config.h"

#include <set>

#include "server/config/param_fields.h"
#include "server/config/yaml_fields.h"
#include "server/core/guidance/tuned_defaults.h"

namespace conav::app {

using config::detail::fail;

ServerConfig default_server_config() {
  ServerConfig c;
  const guidance::TunedDefaults tuned = guidance::tuned_defaults();
  c.params.planner = tuned.planner;
  c.params.guidance = tuned.guidance;
  return c;
}

ServerConfig parse_server_config(const std::string& text, const std::string& source) {
  const YAML::Node root = config::detail::load_mapping(text, source, "a server config");
  ServerConfig c = default_server_config();
  const std::set<std::string> known{"listen",    "metrics_listen", "http_listen", "foxglove_listen",
                                    "log_level", "insecure",       "store",       "tls",
                                    "auth",      "server",         "planner",     "guidance",
                                    "recording"};
  for (const auto& kv : root) {
    const std::string key = config::detail::key_of(kv.first, source, "the server config");
    if (!known.contains(key)) fail(source, "unknown key '" + key + "'");
  }
  for (auto [key, field] :
       {std::pair{"listen", &c.listen}, std::pair{"metrics_listen", &c.metrics_listen},
        std::pair{"log_level", &c.log_level}, std::pair{"store", &c.store},
        std::pair{"http_listen", &c.http_listen},
        std::pair{"foxglove_listen", &c.foxglove_listen}}) {
    if (const YAML::Node v = root[key]) {
      if (!v.IsScalar()) fail(source, std::string(key) + " must be a string");
      *field = v.Scalar();
    }
  }
  static const std::set<std::string> levels{"trace", "debug", "info", "warn", "error"};
  if (!c.store.empty() && !c.store.starts_with("sqlite://") &&
      !c.store.starts_with("postgresql://") && !c.store.starts_with("postgres://")) {
    fail(source, "store must be sqlite:///PATH or postgresql://USER@HOST:PORT/DB");
  }
  if (!levels.contains(c.log_level)) {
    fail(source, "log_level must be trace, debug, info, warn or error, got '" + c.log_level + "'");
  }
  if (const YAML::Node v = root["insecure"])
    config::detail::read_value(v, c.insecure, source, "insecure");
  const auto strings = [&](const YAML::Node& section, const char* name,
                           std::vector<std::pair<const char*, std::string*>> keys) {
    if (!section) return;
    if (!section.IsMap()) fail(source, std::string(name) + " must be a mapping of keys");
    for (const auto& kv : section) {
      const std::string key = config::detail::key_of(kv.first, source, name);
      bool found = false;
      for (auto& [k, out] : keys) {
        if (key != k) continue;
        found = true;
        if (!kv.second.IsScalar()) fail(source, std::string(name) + "." + k + " must be a string");
        *out = kv.second.Scalar();
      }
      if (!found && !(std::string(name) == "auth" && key == "trusted_proxies")) {
        fail(source, "unknown key '" + key + "' in " + name);
      }
    }
  };
  strings(root["tls"], "tls",
          {{"cert", &c.tls.cert}, {"key", &c.tls.key}, {"client_ca", &c.tls.client_ca}});
  strings(root["auth"], "auth", {{"api_keys_file", &c.auth.api_keys_file}});
  if (const YAML::Node auth = root["auth"]; auth && auth.IsMap() && auth["trusted_proxies"]) {
    const YAML::Node proxies = auth["trusted_proxies"];
    if (!proxies.IsSequence()) fail(source, "auth.trusted_proxies must be a list of addresses");
    for (const auto& a : proxies) {
      if (!a.IsScalar()) fail(source, "auth.trusted_proxies must be a list of addresses");
      c.auth.trusted_proxies.push_back(a.Scalar());
    }
  }
  if (c.tls.cert.empty() != c.tls.key.empty()) {
    fail(source, "tls.cert and tls.key go together: give both or neither");
  }
  if (!c.tls.client_ca.empty() && c.tls.cert.empty()) {
    fail(source, "tls.client_ca needs tls.cert and tls.key (mutual TLS is TLS first)");
  }
  config::detail::read_section(
      root["recording"], "recording", [&](auto&& f) { visit_recording(c.recording, f); }, source);
  if (!(c.recording.snapshot_hz > 0.0 && c.recording.snapshot_hz <= 1000.0)) {
    fail(source, "recording.snapshot_hz must be in (0, 1000]");
  }
  if (!(c.recording.max_file_mb >= 0.0)) fail(source, "recording.max_file_mb must be >= 0");
  if (c.recording.profile != "conav" && c.recording.profile != "ros2") {
    fail(source, "recording.profile must be conav or ros2, not '" + c.recording.profile + "'");
  }
  if (!(c.recording.camera_fps > 0.0 && c.recording.camera_fps <= 30.0)) {
    fail(source, "recording.camera_fps must be in (0, 30]");
  }
  if (c.recording.cmd_vel_type != "twist" && c.recording.cmd_vel_type != "twist-stamped") {
    fail(source, "recording.cmd_vel_type must be twist or twist-stamped, not '" +
                     c.recording.cmd_vel_type + "'");
  }
  session::ServerParams& p = c.params;
  config::detail::read_section(
      root["server"], "server", [&](auto&& f) { visit_server_params(p, f); }, source);
  config::detail::read_section(
      root["planner"], "planner", [&](auto&& f) { config::visit_planner_params(p.planner, f); },
      source);
  config::detail::read_section(
      root["guidance"], "guidance", [&](auto&& f) { config::visit_guidance_params(p.guidance, f); },
      source);
  try {
    session::validate(p);
  } catch (const std::invalid_argument& e) {
    fail(source, e.what());
  }
  return c;
}

bool is_loopback_address(const std::string& host_port) {
  std::string host = host_port.substr(0, host_port.rfind(':'));
  if (host.size() >= 2 && host.front() == '[' && host.back() == ']') {
    host = host.substr(1, host.size() - 2);
  }
  return host == "localhost" || host == "::1" || host.rfind("127.", 0) == 0;
}

std::string insecure_reason(const ServerConfig& c) {
  if (c.insecure) return "";
  // The page has no TLS of its own (put a TLS proxy in front): plaintext off loopback only
  // when said so.
  if (!c.http_listen.empty() && !is_loopback_address(c.http_listen)) {
    return "refusing to serve the operator page in plaintext on " + c.http_listen +
           ", which is not a loopback address: serve it on loopback behind a TLS proxy, or "
           "insecure: true";
  }
  // Foxglove's protocol has no credentials at all: every session would be open to anyone.
  if (!c.foxglove_listen.empty() && !is_loopback_address(c.foxglove_listen)) {
    return "refusing to serve the Foxglove endpoint on " + c.foxglove_listen +
           ", which is not a loopback address: its protocol has no credentials, so anyone "
           "reaching it would see every session; reach it through an SSH tunnel, or "
           "insecure: true";
  }
  if (is_loopback_address(c.listen)) return "";
  if (!c.tls.enabled()) {
    return "refusing to serve plaintext on " + c.listen +
           ", which is not a loopback address: set tls.cert and tls.key, or insecure: true";
  }
  if (c.auth.api_keys_file.empty()) {
    return "refusing to serve " + c.listen +
           " without API keys (anyone reaching it could create sessions): set "
           "auth.api_keys_file, or insecure: true";
  }
  return "";
}

std::shared_ptr<grpc::ServerCredentials> server_credentials(const TlsConfig& tls) {
  if (!tls.enabled()) return grpc::InsecureServerCredentials();
  grpc::SslServerCredentialsOptions o(
      tls.client_ca.empty() ? GRPC_SSL_DONT_REQUEST_CLIENT_CERTIFICATE
                            : GRPC_SSL_REQUEST_AND_REQUIRE_CLIENT_CERTIFICATE_AND_VERIFY);
  o.pem_key_cert_pairs.push_back(
      {config::detail::read_file(tls.key), config::detail::read_file(tls.cert)});
  if (!tls.client_ca.empty()) o.pem_root_certs = config::detail::read_file(tls.client_ca);
  return grpc::SslServerCredentials(o);
}

ServerConfig load_server_config(const std::string& path) {
  return parse_server_config(config::detail::read_file(path), path);
}

}  // namespace conav::app
