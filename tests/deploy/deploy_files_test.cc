// deploy/systemd, deploy/container and deploy/k8s: what can be checked without systemd
// running, a container engine or a cluster. The nginx file runs for real in the failover test.
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "server/app/server_config.h"
#include "tests/support/dependency.h"

namespace conav {
namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

const fs::path kDeploy = fs::path(CONAV_SOURCE_DIR) / "deploy";

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// A unit file's keys by section; a key given twice keeps its last value.
std::map<std::string, std::map<std::string, std::string>> parse_unit(const std::string& text) {
  std::map<std::string, std::map<std::string, std::string>> out;
  std::string section;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    if (line.front() == '[' && line.back() == ']') {
      section = line.substr(1, line.size() - 2);
      continue;
    }
    const std::size_t eq = line.find('=');
    EXPECT_NE(eq, std::string::npos) << line;
    if (eq != std::string::npos) out[section][line.substr(0, eq)] = line.substr(eq + 1);
  }
  return out;
}

TEST(SystemdUnitsTest, EachRunsAConavProgramAsConavHardenedAndRestarted) {
  for (const char* name : {"conav-server", "conav-robot", "conav-station"}) {
    SCOPED_TRACE(name);
    const auto unit = parse_unit(read(kDeploy / "systemd" / (std::string(name) + ".service")));
    ASSERT_TRUE(unit.contains("Unit") && unit.contains("Service") && unit.contains("Install"));
    const auto& s = unit.at("Service");
    EXPECT_THAT(s.at("ExecStart"),
                ::testing::StartsWith("/usr/local/bin/" + std::string(name) + " "));
    EXPECT_EQ(s.at("User"), "conav");
    EXPECT_EQ(s.at("Restart"), "always");
    for (const char* key : {"NoNewPrivileges", "ProtectSystem", "ProtectHome", "PrivateTmp",
                            "RestrictAddressFamilies", "SystemCallFilter", "CapabilityBoundingSet",
                            "MemoryDenyWriteExecute", "LockPersonality"}) {
      EXPECT_TRUE(s.contains(key)) << key;
    }
    EXPECT_EQ(s.at("NoNewPrivileges"), "yes");
    EXPECT_EQ(s.at("ProtectSystem"), "strict");
    EXPECT_EQ(unit.at("Install").at("WantedBy"), "multi-user.target");
  }
  const auto server = parse_unit(read(kDeploy / "systemd" / "conav-server.service"));
  EXPECT_EQ(server.at("Service").at("StateDirectory"), "conav conav/recordings")
      << "/var/lib/conav: the store; its recordings folder, which the site's config names";
  EXPECT_THAT(server.at("Service").at("ExecStart"), HasSubstr("/etc/conav/server.yaml"));
}

TEST(SystemdUnitsTest, SystemdAnalyzeVerifiesThem) {
  CONAV_REQUIRE(::system("command -v systemd-analyze > /dev/null 2>&1") == 0,
                "systemd-analyze (package systemd)");
  // The binaries from this build stand in for /usr/local/bin's: verify checks they exist.
  const fs::path dir = fs::temp_directory_path() / ("conav-units-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::string units;
  for (const auto& entry : fs::directory_iterator(kDeploy / "systemd")) {
    std::string text = read(entry.path());
    text =
        std::regex_replace(text, std::regex("/usr/local/bin/"), std::string(CONAV_BIN_DIR) + "/");
    std::ofstream(dir / entry.path().filename()) << text;
    units += ' ';
    units += (dir / entry.path().filename()).string();
  }
  std::string out;
  FILE* p = ::popen(("systemd-analyze verify" + units + " 2>&1").c_str(), "r");
  ASSERT_NE(p, nullptr);
  char buf[512];
  while (const std::size_t n = std::fread(buf, 1, sizeof(buf), p)) out.append(buf, n);
  const int status = ::pclose(p);
  fs::remove_all(dir);
  EXPECT_EQ(status, 0) << out;
  EXPECT_EQ(out, "") << "no unknown key, no missing program";
}

TEST(ContainerFileTest, BuildsWithTheReadmesCommandsAndRunsTheServerUnprivileged) {
  const std::string file = read(kDeploy / "container" / "Containerfile");
  EXPECT_THAT(file, HasSubstr("FROM debian:12 AS build"));
  // The README's set-up and build, word for word, so the container builds as a machine does.
  const std::string build =
      "bash deploy/install-deps.sh && cmake -S . -B build -G Ninja && "
      "cmake --build build";
  EXPECT_THAT(file, HasSubstr("RUN " + build));
  EXPECT_THAT(read(fs::path(CONAV_SOURCE_DIR) / "README.md"), HasSubstr(build));
  std::smatch user;
  ASSERT_TRUE(std::regex_search(file, user, std::regex("\\nUSER (\\S+)\\n")));
  EXPECT_NE(user[1], "root");
  EXPECT_THAT(file, HasSubstr("useradd --system"));
  EXPECT_THAT(file, HasSubstr("ENTRYPOINT [\"/usr/local/bin/conav-server\"]"));
  EXPECT_THAT(file, HasSubstr("COPY deploy/site/server.yaml /etc/conav/server.yaml"));
  EXPECT_TRUE(fs::exists(kDeploy / "site" / "server.yaml"));
}

/// "KIND/NAME". (Appended: GCC 12 warns falsely, -Wrestrict, on literal + string.)
std::string object(const std::string& kind, const std::string& name) {
  std::string k = kind;
  k += '/';
  k += name;
  return k;
}

/// Every document of every manifest, by kind and name.
std::map<std::string, YAML::Node> manifests() {
  std::map<std::string, YAML::Node> out;
  for (const auto& entry : fs::directory_iterator(kDeploy / "k8s")) {
    for (const YAML::Node& doc : YAML::LoadAllFromFile(entry.path().string())) {
      EXPECT_TRUE(doc["apiVersion"] && doc["kind"] && doc["metadata"]["name"]) << entry.path();
      if (doc["kind"].as<std::string>() != "Namespace") {
        EXPECT_EQ(doc["metadata"]["namespace"].as<std::string>(), "conav") << entry.path();
      }
      out[object(doc["kind"].as<std::string>(), doc["metadata"]["name"].as<std::string>())] = doc;
    }
  }
  return out;
}

bool selects(const YAML::Node& selector, const YAML::Node& labels) {
  for (const auto& kv : selector) {
    const std::string key = kv.first.as<std::string>();
    if (!labels[key] || labels[key].as<std::string>() != kv.second.as<std::string>()) return false;
  }
  return selector.size() > 0;
}

TEST(KubernetesTest, TheManifestsHaveWhatASiteNeedsAndReferToEachOther) {
  const auto m = manifests();
  for (const char* k :
       {"Namespace/conav", "Deployment/conav-server", "Service/conav-server",
        "ConfigMap/conav-server-config", "Secret/conav-secrets", "PodDisruptionBudget/conav-server",
        "ConfigMap/conav-proxy-config", "Deployment/conav-proxy", "Service/conav-proxy"}) {
    EXPECT_TRUE(m.contains(k)) << k;
  }
  const YAML::Node d = m.at("Deployment/conav-server")["spec"];
  const int replicas = d["replicas"].as<int>();
  EXPECT_GE(replicas, 2);
  const YAML::Node labels = d["template"]["metadata"]["labels"];
  EXPECT_TRUE(selects(d["selector"]["matchLabels"], labels));
  EXPECT_TRUE(selects(m.at("Service/conav-server")["spec"]["selector"], labels));
  const YAML::Node pdb = m.at("PodDisruptionBudget/conav-server")["spec"];
  EXPECT_TRUE(selects(pdb["selector"]["matchLabels"], labels));
  EXPECT_LT(pdb["minAvailable"].as<int>(), replicas) << "a drain can go on";
  EXPECT_TRUE(d["template"]["spec"]["securityContext"]["runAsNonRoot"].as<bool>());

  const YAML::Node c = d["template"]["spec"]["containers"][0];
  for (const char* probe : {"readinessProbe", "livenessProbe"}) {
    const YAML::Node cmd = c[probe]["exec"]["command"];
    ASSERT_TRUE(cmd.IsSequence()) << probe;
    EXPECT_EQ(cmd[cmd.size() - 1].as<std::string>(), "health") << "gRPC health, " << probe;
  }
  std::set<std::string> volumes;
  for (const YAML::Node& v : d["template"]["spec"]["volumes"]) {
    volumes.insert(v["name"].as<std::string>());
    if (v["configMap"]) {
      EXPECT_TRUE(m.contains(object("ConfigMap", v["configMap"]["name"].as<std::string>())));
    }
    if (v["secret"]) {
      EXPECT_TRUE(m.contains(object("Secret", v["secret"]["secretName"].as<std::string>())));
    }
  }
  std::map<std::string, std::string> mounted;
  for (const YAML::Node& v : c["volumeMounts"]) {
    EXPECT_TRUE(volumes.contains(v["name"].as<std::string>()));
    mounted[v["name"].as<std::string>()] = v["mountPath"].as<std::string>();
  }
  const YAML::Node ports = c["ports"];
  EXPECT_EQ(ports[0]["containerPort"].as<int>(), 50051);

  // The ConfigMap's server.yaml is a valid server config on the shared store, whose files
  // are where the Secret is mounted, and the container runs it.
  const std::string yaml =
      m.at("ConfigMap/conav-server-config")["data"]["server.yaml"].as<std::string>();
  const app::ServerConfig config = app::parse_server_config(yaml, "configmap server.yaml");
  EXPECT_THAT(config.store, ::testing::StartsWith("postgresql://"));
  EXPECT_EQ(config.tls.cert, mounted.at("secrets") + "/tls.crt");
  EXPECT_EQ(config.auth.api_keys_file, mounted.at("secrets") + "/api_keys");
  EXPECT_EQ(app::insecure_reason(config), "") << "TLS and API keys off loopback";
  EXPECT_EQ(c["args"][1].as<std::string>(), mounted.at("config") + "/server.yaml");
  const YAML::Node secret = m.at("Secret/conav-secrets")["stringData"];
  for (const char* key : {"tls.crt", "tls.key", "api_keys", "ca.crt", "pgpassword"}) {
    EXPECT_TRUE(secret[key]) << key;
  }
}

TEST(KubernetesTest, TheProxyRoutesBySessionOnARingHash) {
  const auto m = manifests();
  const YAML::Node envoy =
      YAML::Load(m.at("ConfigMap/conav-proxy-config")["data"]["envoy.yaml"].as<std::string>());
  const YAML::Node cluster = envoy["static_resources"]["clusters"][0];
  EXPECT_EQ(cluster["lb_policy"].as<std::string>(), "RING_HASH");
  EXPECT_EQ(cluster["type"].as<std::string>(), "STRICT_DNS") << "follows the headless Service";
  EXPECT_EQ(cluster["health_checks"][0]["grpc_health_check"]["service_name"].as<std::string>(),
            "conav.v1.CoNav");
  const YAML::Node route =
      envoy["static_resources"]["listeners"][0]["filter_chains"][0]["filters"][0]["typed_config"]
           ["route_config"]["virtual_hosts"][0]["routes"][0]["route"];
  EXPECT_EQ(route["hash_policy"][0]["header"]["header_name"].as<std::string>(), "x-conav-session");
  EXPECT_EQ(route["timeout"].as<std::string>(), "0s") << "streams last the drive";
  EXPECT_EQ(route["cluster"].as<std::string>(), cluster["name"].as<std::string>());
  const std::string address = cluster["load_assignment"]["endpoints"][0]["lb_endpoints"][0]
                                     ["endpoint"]["address"]["socket_address"]["address"]
                                         .as<std::string>();
  EXPECT_THAT(address, ::testing::StartsWith("conav-server.conav."));
  EXPECT_TRUE(m.at("Service/conav-server")["spec"]["clusterIP"].as<std::string>() == "None");
}

TEST(NginxConfTest, HashesOnTheSessionHeaderWithLongStreamTimeouts) {
  const std::string conf = read(kDeploy / "nginx" / "conav.conf");
  EXPECT_THAT(conf, HasSubstr("hash $http_x_conav_session consistent;"));
  EXPECT_THAT(conf, HasSubstr("grpc_pass grpc://conav_replicas;"));
  EXPECT_THAT(conf, HasSubstr("http2;"));
  EXPECT_THAT(conf, HasSubstr("grpc_read_timeout 3600s;"));
  // No passive marks: nginx would keep a restarted replica marked while drive streams last.
  EXPECT_THAT(conf, HasSubstr("max_fails=0;"));
  EXPECT_THAT(conf, ::testing::Not(HasSubstr("max_fails=1")));
}

}  // namespace
}  // namespace conav
