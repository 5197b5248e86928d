#include <cstdio>

#include "clients/common/connection.h"
#include "clients/ctl/ctl.h"

namespace conav::ctl {

Command add_close_session(CLI::App& app) {
  struct Options {
    std::string id, token;
  };
  auto o = std::make_shared<Options>();
  CLI::App* c = app.add_subcommand("close", "Close a session");
  c->add_option("id", o->id, "Session id")->required();
  c->add_option("--token", o->token, "The session's token")->required();
  return {c, [o](Ctl& ctl) {
            grpc::ClientContext ctx;
            clients::authorize(ctx, o->id, o->token);
            v1::CloseSessionResponse resp;
            check(ctl.stub->CloseSession(&ctx, {}, &resp));
            if (ctl.json) {
              std::printf("{\"closed\": \"%s\"}\n", o->id.c_str());
            } else {
              std::printf("closed %s\n", o->id.c_str());
            }
            return 0;
          }};
}

}  // namespace conav::ctl
