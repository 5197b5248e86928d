#include <cstdio>
#include <iostream>

#include "clients/ctl/ctl.h"

namespace conav::ctl {
namespace {

int run(Ctl& ctl) {
  v1::ListMapsRequest req;
  v1::ListMapsResponse all;
  do {  // Every page.
    grpc::ClientContext ctx;
    ctl.server_call(ctx);
    v1::ListMapsResponse page;
    check(ctl.stub->ListMaps(&ctx, req, &page));
    for (auto& m : *page.mutable_maps()) *all.add_maps() = std::move(m);
    req.set_page_token(page.next_page_token());
  } while (!req.page_token().empty());
  if (ctl.json) {
    std::cout << to_json(all) << '\n';
  } else {
    for (const auto& m : all.maps()) {
      std::printf("%-17s %-12s %d obstacles", m.map_id().c_str(), m.map().name().c_str(),
                  m.map().obstacles_size());
      if (m.map().has_grid()) {
        const v1::OccupancyGrid& g = m.map().grid();
        std::printf(", grid %u x %u cells of %g m", g.width(), g.height(), g.resolution_m());
      }
      std::printf("\n");
    }
  }
  return 0;
}

}  // namespace

Command add_list_maps(CLI::App& app) {
  return {app.add_subcommand("maps", "List the maps the API key may use"), run};
}

}  // namespace conav::ctl
