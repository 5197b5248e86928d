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
  if (ctl.json) {
    std::cout << to_json(info) << '\n';
  } else {
    print_info(info);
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
