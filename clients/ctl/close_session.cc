#include <cstdio>

#include "clients/ctl/ctl.h"

namespace conav::ctl {
namespace {

struct Options {
  std::string id, token;
};

int run(Ctl& ctl, const Options& o) {
  grpc::ClientContext ctx;
  ctl.session_call(ctx, o.id, o.token);
  v1::CloseSessionResponse resp;
  check(ctl.stub->CloseSession(&ctx, {}, &resp));
  if (ctl.json) {
    std::printf("{\"closed\": \"%s\"}\n", o.id.c_str());
  } else {
    std::printf("closed %s\n", o.id.c_str());
  }
  return 0;
}

}  // namespace

Command add_close_session(CLI::App& app) {
  auto o = std::make_shared<Options>();
  CLI::App* c = app.add_subcommand("close", "Close a session");
  c->add_option("id", o->id, "Session id")->required();
  c->add_option("--token", o->token, "The session's token (default: the API key)");
  return {c, [o](Ctl& ctl) { return run(ctl, *o); }};
}

}  // namespace conav::ctl
