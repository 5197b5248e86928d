// conav-server with TLS, mutual TLS and API keys, against the real clients, over loopback. The
// certificates are made for the run by deploy/make-test-pki.sh (the openssl command).
#include <signal.h>

#include <fstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/integration/process.h"

namespace conav::testing {
namespace {

using nlohmann::json;
using ::testing::HasSubstr;

const std::string kServer = CONAV_SERVER_PATH;
const std::string kCtl = CONAV_CTL_PATH;
const std::string kMock = CONAV_MOCK_PATH;
const std::string kSource = CONAV_SOURCE_DIR;

constexpr const char* kOperatorKey = "0123456789abcdef0123456789abcdef";

/// A throwaway PKI and API keys file, made once for the suite.
class TlsTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    pki_ = new std::string(temp_path("pki"));
    const ProcessResult made = run_process("bash " + kSource + "/deploy/make-test-pki.sh " + *pki_);
    ASSERT_EQ(made.exit_code, 0) << made.err;
    std::ofstream(*pki_ + "/keys") << "# test keys\nops operator " << kOperatorKey << "\n";
  }
  static void TearDownTestSuite() {
    run_process("rm -rf " + *pki_);
    delete pki_;
  }
  static std::string file(const std::string& name) { return *pki_ + "/" + name; }

  /// A server with this config text; returns its address.
  std::string serve(const std::string& config) {
    const std::string path = temp_path("server.yaml");
    std::ofstream(path) << config;
    server_ = std::make_unique<ChildProcess>(
        std::vector<std::string>{kServer, "--config", path, "--listen", "127.0.0.1:0",
                                 "--metrics-listen", "off", "--store", test_store()});
    return start_server(*server_);
  }
  void TearDown() override {
    if (!server_) return;
    server_->signal(SIGTERM);
    EXPECT_EQ(server_->wait(5000), 0);
  }
  std::string tls_config(bool mutual) const {
    std::string c = "tls:\n  cert: " + file("server.pem") + "\n  key: " + file("server.key") + "\n";
    if (mutual) c += "  client_ca: " + file("ca.pem") + "\n";
    return c;
  }

  static std::string* pki_;
  std::unique_ptr<ChildProcess> server_;
};
std::string* TlsTest::pki_ = nullptr;

TEST_F(TlsTest, ATlsClientIsServedAndPlaintextOrAWrongCaIsNot) {
  const std::string address = serve(tls_config(false));
  const std::string ctl = kCtl + " --server " + address;
  const ProcessResult ok = run_process(ctl + " --tls-ca " + file("ca.pem") + " health");
  EXPECT_EQ(ok.exit_code, 0) << ok.err;
  EXPECT_THAT(ok.out, HasSubstr("SERVING"));
  const ProcessResult plain = run_process(ctl + " health");
  EXPECT_EQ(plain.exit_code, 2);
  EXPECT_THAT(plain.err, HasSubstr("no conav-server answers"));
  const ProcessResult wrong = run_process(ctl + " --tls-ca " + file("other-ca.pem") + " health");
  EXPECT_EQ(wrong.exit_code, 2);
  EXPECT_THAT(wrong.err, HasSubstr("over TLS"));
}

TEST_F(TlsTest, UnderMutualTlsAClientNeedsItsCertificate) {
  const std::string address = serve(tls_config(true));
  const std::string ctl = kCtl + " --server " + address + " --tls-ca " + file("ca.pem");
  const ProcessResult bare = run_process(ctl + " health");
  EXPECT_EQ(bare.exit_code, 2) << bare.out;
  const ProcessResult with = run_process(ctl + " --tls-cert " + file("client.pem") + " --tls-key " +
                                         file("client.key") + " health");
  EXPECT_EQ(with.exit_code, 0) << with.err;
  EXPECT_THAT(with.out, HasSubstr("SERVING"));
}

TEST_F(TlsTest, MockSessionsReachTheGoalOverTlsWithAnApiKeyAndNotWithout) {
  const std::string address =
      serve(tls_config(false) + "auth:\n  api_keys_file: " + file("keys") + "\n");
  const std::string mock = kMock + " --server " + address + " --tls-ca " + file("ca.pem");
  const ProcessResult refused = run_process(mock + " --json");
  EXPECT_NE(refused.exit_code, 0);
  EXPECT_THAT(refused.out + refused.err, HasSubstr("UNAUTHENTICATED"));
  const ProcessResult r = run_process("CONAV_API_KEY=" + std::string(kOperatorKey) + " " + mock +
                                      " --sessions 2 --json");
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_EQ(json::parse(r.out)["reached_goal"], 2);
}

TEST(ServerRefusalTest, PlaintextOffLoopbackIsRefusedInOneLine) {
  // Refused before it listens: nothing is bound.
  const ProcessResult r = run_process(kServer + " --listen 0.0.0.0:0 --metrics-listen off");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("refusing to serve plaintext on 0.0.0.0:0"));
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1);
}

}  // namespace
}  // namespace conav::testing
