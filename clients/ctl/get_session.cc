#include <iostream>

#include "clients/ctl/ctl.h"

namespace conav::ctl {
namespace {

struct Options {
  std::string id, token;
};

int run(Ctl& ctl, const Options& o) {
  grpc::ClientContext ctx;
  ctl.session_call(ctx, o.id, o.token);
  v1::GetSessionRequest req;
  req.set_session_id(o.id);
  v1::SessionInfo info;
  check(ctl.stub->GetSession(&ctx, req, &info));
  // Which replica answered (behind a load balancer, the one that serves the session).
  std::string replica;
  const auto& md = ctx.GetServerInitialMetadata();
  if (const auto it = md.find("x-conav-replica"); it != md.end()) {
    replica.assign(it->second.data(), it->second.size());
  }
  if (ctl.json) {
    const std::string body = to_json(info);
    std::cout << "{\"replica\":\"" << replica << "\"," << body.substr(1) << '\n';
  } else {
    print_info(info);
    std::cout << "replica    " << replica << '\n';
  }
  return 0;
}

}  // namespace

Command add_get_session(CLI::App& app) {
  auto o = std::make_shared<Options>();
  CLI::App* g = app.add_subcommand("get", "Show one session");
  g->add_option("id", o->id, "Session id")->required();
  g->add_option("--token", o->token, "Its token or watch token (default: the API key)");
  return {g, [o](Ctl& ctl) { return run(ctl, *o); }};
}

}  // namespace conav::ctl
