#include <cstdio>
#include <iostream>

#include "clients/ctl/ctl.h"

namespace conav::ctl {

Command add_list_maps(CLI::App& app) {
  return {app.add_subcommand("maps", "List maps"), [](Ctl& ctl) {
            grpc::ClientContext ctx;
            v1::ListMapsResponse resp;
            check(ctl.stub->ListMaps(&ctx, {}, &resp));
            if (ctl.json) {
              std::cout << to_json(resp) << '\n';
            } else {
              for (const auto& m : resp.maps()) {
                std::printf("%-10s %-12s %d obstacles\n", m.map_id().c_str(),
                            m.map().name().c_str(), m.map().obstacles_size());
              }
            }
            return 0;
          }};
}

}  // namespace conav::ctl
