// conav-ctl: create, inspect, watch and close sessions on a conav-server. Each subcommand is
// in a file of its own (ctl.h lists them).
#include <cstdio>
#include <map>

#include <CLI/CLI.hpp>

#include "clients/common/command_line.h"
#include "clients/common/connection.h"
#include "clients/ctl/ctl.h"

int main(int argc, char** argv) {
  CLI::App app{"conav-ctl: sessions and maps on a conav-server"};
  conav::clients::ConnectionOptions connection;
  conav::ctl::Ctl ctl;
  conav::clients::add_connection_flags(app, connection);
  app.add_flag("--json", ctl.json, "Print JSON");
  app.require_subcommand(1);
  std::map<const CLI::App*, conav::ctl::Run> runs;
  for (auto* add :
       {conav::ctl::add_create_session, conav::ctl::add_list_sessions, conav::ctl::add_get_session,
        conav::ctl::add_close_session, conav::ctl::add_watch, conav::ctl::add_health,
        conav::ctl::add_list_maps, conav::ctl::add_upload_map, conav::ctl::add_get_map,
        conav::ctl::add_replay, conav::ctl::add_convert}) {
    conav::ctl::Command c = add(app);
    runs[c.app] = std::move(c.run);
  }
  if (const auto code = conav::clients::parse_command_line(app, argc, argv, "conav-ctl")) {
    return *code;
  }
  try {
    // replay and convert read files: they have no server to reach.
    if (const std::string name = app.get_subcommands().front()->get_name();
        name == "replay" || name == "convert") {
      return runs.at(app.get_subcommands().front())(ctl);
    }
    ctl.channel = conav::clients::connect(connection);
    ctl.api_key = connection.api_key;
    ctl.stub = conav::v1::CoNav::NewStub(ctl.channel);
    return runs.at(app.get_subcommands().front())(ctl);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "conav-ctl: error: %s\n", e.what());
    return 2;
  }
}
