#include <cstdio>
#include <iostream>

#include "clients/ctl/ctl.h"

namespace conav::ctl {
namespace {

int run(Ctl& ctl) {
  grpc::ClientContext ctx;
  ctl.server_call(ctx);
  v1::ListSessionsResponse resp;
  check(ctl.stub->ListSessions(&ctx, {}, &resp));
  if (ctl.json) {
    std::cout << to_json(resp) << '\n';
  } else {
    for (const auto& i : resp.sessions()) print_info(i);
    if (resp.sessions().empty()) std::printf("no sessions\n");
  }
  return 0;
}

}  // namespace

Command add_list_sessions(CLI::App& app) {
  return {app.add_subcommand("list", "List the sessions the API key may see"), run};
}

}  // namespace conav::ctl
