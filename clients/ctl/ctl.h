#pragma once

// conav-ctl's pieces: each subcommand lives in a file of its own and registers itself on the
// command line with an add_* function that returns how to run it.

#include <functional>
#include <memory>
#include <stdexcept>
#include <string>

#include <google/protobuf/message.h>
#include <grpcpp/grpcpp.h>
#include <CLI/CLI.hpp>

#include "conav/v1/conav.grpc.pb.h"
#include "server/config/map_yaml.h"

namespace conav::ctl {

/// What every subcommand gets: the server's channel and stub, the API key, the output format.
struct Ctl {
  std::shared_ptr<grpc::Channel> channel;
  std::unique_ptr<v1::CoNav::Stub> stub;
  std::string api_key;
  bool json = false;

  /// A server-wide call's context (the API key).
  void server_call(grpc::ClientContext& ctx) const;
  /// A call on session `id`: its token when given, else the API key.
  void session_call(grpc::ClientContext& ctx, const std::string& id,
                    const std::string& token) const;
};

/// Runs a parsed subcommand; returns the exit code.
using Run = std::function<int(Ctl&)>;
/// A subcommand as registered: its part of the command line, and how to run it.
struct Command {
  CLI::App* app;
  Run run;
};

Command add_create_session(CLI::App& app);
Command add_list_sessions(CLI::App& app);
Command add_list_maps(CLI::App& app);
Command add_get_session(CLI::App& app);
Command add_close_session(CLI::App& app);
Command add_watch(CLI::App& app);
Command add_health(CLI::App& app);
Command add_replay(CLI::App& app);
Command add_convert(CLI::App& app);
Command add_upload_map(CLI::App& app);
Command add_get_map(CLI::App& app);

/// A failed call, as one line for people ("CODE: message").
struct Failure : std::runtime_error {
  using std::runtime_error::runtime_error;
};
/// @throws Failure unless `s` is OK.
void check(const grpc::Status& s);

/// Uploads a map file's map (in parts: a grid of any size); returns the server's answer (the
/// map's id, the map without its cells).
/// @throws Failure when the server refuses it.
v1::MapInfo upload_map_file(Ctl& ctl, const config::MapDocument& doc);

/// A message as JSON with the proto's field names and every field shown.
std::string to_json(const google::protobuf::Message& m);
const char* state_name(v1::SessionState s);
/// One line per session.
void print_info(const v1::SessionInfo& info);

}  // namespace conav::ctl
