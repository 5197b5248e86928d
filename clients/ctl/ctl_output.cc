#include <cstdio>

#include <google/protobuf/util/json_util.h>

#include "clients/common/connection.h"
#include "clients/ctl/ctl.h"

namespace conav::ctl {

void Ctl::server_call(grpc::ClientContext& ctx) const { clients::add_api_key(ctx, api_key); }

void Ctl::session_call(grpc::ClientContext& ctx, const std::string& id,
                       const std::string& token) const {
  if (token.empty()) {
    ctx.AddMetadata("x-conav-session", id);
    clients::add_api_key(ctx, api_key);
  } else {
    clients::authorize(ctx, id, token);
  }
}

void check(const grpc::Status& s) {
  if (!s.ok()) throw Failure(clients::describe(s));
}

std::string to_json(const google::protobuf::Message& m) {
  std::string out;
  google::protobuf::util::JsonPrintOptions o;
  o.preserve_proto_field_names = true;
  o.always_print_primitive_fields = true;
  (void)google::protobuf::util::MessageToJsonString(m, &out, o);
  return out;
}

const char* state_name(v1::SessionState s) {
  switch (s) {
    case v1::SESSION_STATE_PLANNING:
      return "planning";
    case v1::SESSION_STATE_READY:
      return "ready";
    case v1::SESSION_STATE_FAILED:
      return "failed";
    case v1::SESSION_STATE_AT_GOAL:
      return "at goal";
    default:
      return "?";
  }
}

void print_info(const v1::SessionInfo& i) {
  const std::string path = i.has_path_id() ? std::to_string(i.path_id()) : "-";
  std::printf("%-14s %-8s %-9s nodes %6u  path %5s  robot (%.2f, %.2f)%s%s%s\n",
              i.session_id().c_str(), i.map_id().c_str(), state_name(i.state()), i.tree_nodes(),
              path.c_str(), i.robot_pose().x_m(), i.robot_pose().y_m(),
              i.shared_tree() ? "  shared tree" : "", i.pilot_connected() ? "  pilot" : "",
              i.robot_connected() ? "  robot" : "");
  if (!i.failure().empty()) std::printf("  failure: %s\n", i.failure().c_str());
}

}  // namespace conav::ctl
