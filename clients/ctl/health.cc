#include <cstdio>

#include "clients/ctl/ctl.h"
#include "grpc/health/v1/health.grpc.pb.h"

namespace conav::ctl {
namespace {

int run(Ctl& ctl, const std::string& service) {
  auto health = grpc::health::v1::Health::NewStub(ctl.channel);
  grpc::ClientContext ctx;
  grpc::health::v1::HealthCheckRequest req;
  req.set_service(service);
  grpc::health::v1::HealthCheckResponse resp;
  check(health->Check(&ctx, req, &resp));
  const bool serving = resp.status() == grpc::health::v1::HealthCheckResponse::SERVING;
  const char* word = serving ? "SERVING" : "NOT_SERVING";
  if (ctl.json) {
    std::printf("{\"status\": \"%s\"}\n", word);
  } else {
    std::printf("%s\n", word);
  }
  return serving ? 0 : 1;
}

}  // namespace

Command add_health(CLI::App& app) {
  auto service = std::make_shared<std::string>();
  CLI::App* h = app.add_subcommand("health", "Ask the server's grpc.health.v1 service");
  h->add_option("--service", *service,
                "The service to ask about (e.g. conav.v1.CoNav); default: the whole server");
  return {h, [service](Ctl& ctl) { return run(ctl, *service); }};
}

}  // namespace conav::ctl
