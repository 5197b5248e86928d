#include <iostream>

#include "clients/ctl/ctl.h"

namespace conav::ctl {

Command add_get_session(CLI::App& app) {
  auto id = std::make_shared<std::string>();
  CLI::App* g = app.add_subcommand("get", "Show one session");
  g->add_option("id", *id, "Session id")->required();
  return {g, [id](Ctl& ctl) {
            grpc::ClientContext ctx;
            v1::GetSessionRequest req;
            req.set_session_id(*id);
            v1::SessionInfo info;
            check(ctl.stub->GetSession(&ctx, req, &info));
            if (ctl.json) {
              std::cout << to_json(info) << '\n';
            } else {
              print_info(info);
            }
            return 0;
          }};
}

}  // namespace conav::ctl
