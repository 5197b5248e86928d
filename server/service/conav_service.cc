#include "server/service/conav_service.h"

#include "proto/convert/geometry_wire.h"
#include "proto/convert/session_wire.h"
#include "proto/convert/tree_wire.h"
#include "server/service/reactors.h"
#include "server/service/session_stream.h"
#include "server/service/status.h"

namespace conav::service {

using grpc::Status;
using grpc::StatusCode;
using session::ErrorCode;
using session::ServiceError;

namespace {

/// Runs `body` and finishes the unary call with its status, mapping API errors.
template <class Body>
grpc::ServerUnaryReactor* unary(CoNavService& svc, grpc::CallbackServerContext* ctx, Body body) {
  grpc::ServerUnaryReactor* reactor = ctx->DefaultReactor();
  try {
    body();
    reactor->Finish(Status::OK);
  } catch (const ServiceError& e) {
    reactor->Finish(svc.failed(to_status(e)));
  } catch (const std::exception& e) {
    reactor->Finish(svc.failed(Status(StatusCode::INTERNAL, e.what())));
  }
  return reactor;
}

}  // namespace

CoNavService::CoNavService(session::SessionManager& manager, ServiceHooks hooks)
    : manager_(manager), hooks_(std::move(hooks)) {
  if (hooks_.on_plan) manager_.set_plan_observer(hooks_.on_plan);
}

CoNavService::~CoNavService() = default;

Status CoNavService::failed(const Status& s) const {
  if (hooks_.on_error) hooks_.on_error(s.error_code());
  return s;
}

void CoNavService::add_stream(StoppableStream* s) {
  const std::lock_guard lock(streams_mutex_);
  streams_.insert(s);
}

void CoNavService::remove_stream(StoppableStream* s) {
  const std::lock_guard lock(streams_mutex_);
  streams_.erase(s);
}

std::size_t CoNavService::open_streams() const {
  const std::lock_guard lock(streams_mutex_);
  return streams_.size();
}

void CoNavService::begin_shutdown() {
  shutting_down_ = true;
  manager_.shutdown();
  const std::lock_guard lock(streams_mutex_);
  for (StoppableStream* s : streams_) {
    s->stop(Status(StatusCode::UNAVAILABLE, "the server is shutting down"));
  }
}

grpc::ServerUnaryReactor* CoNavService::UploadMap(grpc::CallbackServerContext* ctx,
                                                  const v1::UploadMapRequest* req,
                                                  v1::MapInfo* resp) {
  return unary(*this, ctx, [&] {
    const geometry::Map map = convert::from_proto(req->map());
    resp->set_map_id(manager_.maps().upload(map, req->map().name()));
    *resp->mutable_map() = req->map();
  });
}

grpc::ServerUnaryReactor* CoNavService::ListMaps(grpc::CallbackServerContext* ctx,
                                                 const v1::ListMapsRequest*,
                                                 v1::ListMapsResponse* resp) {
  return unary(*this, ctx, [&] {
    for (const auto& e : manager_.maps().list()) {
      v1::MapInfo* m = resp->add_maps();
      m->set_map_id(e.id);
      *m->mutable_map() = convert::to_proto(e.map, e.name);
    }
  });
}

grpc::ServerUnaryReactor* CoNavService::CreateSession(grpc::CallbackServerContext* ctx,
                                                      const v1::CreateSessionRequest* req,
                                                      v1::CreateSessionResponse* resp) {
  return unary(*this, ctx, [&] {
    const session::SessionManager::Created c =
        manager_.create(convert::from_proto(*req, manager_.params()));
    resp->set_session_id(c.id);
    resp->set_token(c.token);
    convert::fill(c.session->info(), resp->mutable_info());
    if (hooks_.on_sessions) hooks_.on_sessions(manager_.list().size());
  });
}

grpc::ServerUnaryReactor* CoNavService::GetSession(grpc::CallbackServerContext* ctx,
                                                   const v1::GetSessionRequest* req,
                                                   v1::SessionInfo* resp) {
  return unary(*this, ctx, [&] { convert::fill(manager_.find(req->session_id())->info(), resp); });
}

grpc::ServerUnaryReactor* CoNavService::ListSessions(grpc::CallbackServerContext* ctx,
                                                     const v1::ListSessionsRequest*,
                                                     v1::ListSessionsResponse* resp) {
  return unary(*this, ctx, [&] {
    for (const auto& s : manager_.list()) convert::fill(s->info(), resp->add_sessions());
  });
}

grpc::ServerUnaryReactor* CoNavService::CloseSession(grpc::CallbackServerContext* ctx,
                                                     const v1::CloseSessionRequest*,
                                                     v1::CloseSessionResponse*) {
  return unary(*this, ctx, [&] {
    manager_.close(metadata(ctx, "x-conav-session"), metadata(ctx, "x-conav-token"));
    if (hooks_.on_sessions) hooks_.on_sessions(manager_.list().size());
  });
}

grpc::ServerUnaryReactor* CoNavService::UpdateObstacles(grpc::CallbackServerContext* ctx,
                                                        const v1::UpdateObstaclesRequest* req,
                                                        v1::UpdateObstaclesResponse* resp) {
  return unary(*this, ctx, [&] {
    const auto s = authorize(*this, ctx);
    convert::DynamicObstacles obs = convert::from_proto(*req);
    resp->set_count(static_cast<std::uint32_t>(obs.size()));
    s->set_obstacles(std::move(obs));
  });
}

grpc::ServerUnaryReactor* CoNavService::GetTree(grpc::CallbackServerContext* ctx,
                                                const v1::GetTreeRequest* req,
                                                v1::TreeResponse* resp) {
  return unary(*this, ctx, [&] {
    const auto s = manager_.find(req->session_id());
    const auto tree = s->tree();
    if (!tree) {
      throw ServiceError(ErrorCode::kFailedPrecondition, "session '" + req->session_id() +
                                                             "' has no tree yet (still planning or "
                                                             "failed); see GetSession");
    }
    convert::fill(*tree, s->current_path(), resp);
  });
}

grpc::ServerBidiReactor<v1::PilotCommand, v1::GuidanceReply>* CoNavService::Pilot(
    grpc::CallbackServerContext* ctx) {
  return make_pilot_reactor(*this, ctx);
}

grpc::ServerBidiReactor<v1::RobotState, v1::DriveCommand>* CoNavService::Robot(
    grpc::CallbackServerContext* ctx) {
  return make_robot_reactor(*this, ctx);
}

grpc::ServerWriteReactor<v1::SessionSnapshot>* CoNavService::Watch(grpc::CallbackServerContext*,
                                                                   const v1::WatchRequest* req) {
  return make_watch_reactor(*this, req);
}

}  // namespace conav::service
