#include <cstdio>
#include <iostream>

#include "clients/common/map_transfer.h"
#include "clients/ctl/ctl.h"

namespace conav::ctl {
namespace {

struct Options {
  std::string file;
};

int run(Ctl& ctl, const Options& o) {
  const config::MapDocument doc = config::load_map_file(o.file);
  const v1::MapInfo info = upload_map_file(ctl, doc);
  if (ctl.json) {
    std::cout << to_json(info) << '\n';
  } else {
    std::printf("%s\n", info.map_id().c_str());
  }
  return 0;
}

}  // namespace

v1::MapInfo upload_map_file(Ctl& ctl, const config::MapDocument& doc) {
  grpc::ClientContext ctx;
  ctl.server_call(ctx);
  try {
    return clients::upload_map(*ctl.stub, ctx, doc.map, doc.name);
  } catch (const std::runtime_error& e) {
    throw Failure(e.what());
  }
}

Command add_upload_map(CLI::App& app) {
  auto o = std::make_shared<Options>();
  CLI::App* c = app.add_subcommand(
      "upload-map", "Upload a map file (conav YAML, or a map_server YAML + image); prints its id");
  c->add_option("file", o->file, "The map's YAML")->required()->check(CLI::ExistingFile);
  return {c, [o](Ctl& ctl) { return run(ctl, *o); }};
}

}  // namespace conav::ctl
