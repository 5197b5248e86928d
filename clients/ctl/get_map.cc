#include <cstdio>
#include <filesystem>
#include <iostream>

#include "clients/common/map_transfer.h"
#include "clients/ctl/ctl.h"
#include "proto/convert/geometry_wire.h"
#include "server/config/grid_map.h"
#include "server/core/geometry/distance_field.h"

namespace conav::ctl {
namespace {

struct Options {
  std::string id, pgm;
};

int run(Ctl& ctl, const Options& o) {
  grpc::ClientContext ctx;
  ctl.server_call(ctx);
  std::string name;
  geometry::Map map;
  try {
    map = clients::download_map(*ctl.stub, ctx, o.id, &name);
  } catch (const std::runtime_error& e) {
    throw Failure(e.what());
  }
  const geometry::Bounds& b = map.bounds;
  if (!o.pgm.empty()) {
    if (!map.grid) throw Failure("map '" + o.id + "' has no grid to write as a PGM");
    // The pair: OUT.pgm and OUT.yaml beside it, as map_saver writes them.
    const std::string yaml = std::filesystem::path(o.pgm).replace_extension(".yaml").string();
    config::write_map_server(map, name, yaml, o.pgm);
    std::fprintf(stderr, "conav-ctl: wrote %s and %s\n", yaml.c_str(), o.pgm.c_str());
  }
  if (ctl.json) {
    v1::MapInfo info;
    info.set_map_id(o.id);
    *info.mutable_map() = convert::to_proto(map, name);
    std::cout << to_json(info) << '\n';
    return 0;
  }
  std::printf("%s %s: [%g, %g] x [%g, %g] m, %zu obstacles", o.id.c_str(), name.c_str(), b.x_min,
              b.x_max, b.y_min, b.y_max, map.obstacles.size());
  if (map.grid) {
    const geometry::OccupancyGrid& g = map.grid->grid();
    std::printf(", grid %u x %u cells of %g m", g.width, g.height, g.resolution_m);
  }
  std::printf("\n");
  return 0;
}

}  // namespace

Command add_get_map(CLI::App& app) {
  auto o = std::make_shared<Options>();
  CLI::App* c = app.add_subcommand("get-map",
                                   "Show a map; --pgm writes its grid back as a "
                                   "map_server pair (OUT.pgm and OUT.yaml)");
  c->add_option("id", o->id, "The map's id (maps lists them)")->required();
  c->add_option("--pgm", o->pgm, "Write the grid here, and its YAML beside it");
  return {c, [o](Ctl& ctl) { return run(ctl, *o); }};
}

}  // namespace conav::ctl
