#include "server/service/conav_service.h"

#include "proto/convert/geometry_wire.h"
#include "proto/convert/scan_wire.h"
#include "proto/convert/tree_wire.h"
#include "proto/convert/wire_error.h"
#include "server/convert/session_wire.h"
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
  Status status = Status::OK;
  try {
    body();
  } catch (const ServiceError& e) {
    status = svc.failed(to_status(e));
  } catch (const convert::WireError& e) {
    status = svc.failed(Status(StatusCode::INVALID_ARGUMENT, e.what()));
  } catch (const std::exception& e) {
    status = svc.failed(Status(StatusCode::INTERNAL, e.what()));
  }
  svc.answer(ctx, status, [reactor](const Status& s) { reactor->Finish(s); });
  return reactor;
}

bool is_auth_failure(const Status& s) {
  return s.error_code() == StatusCode::UNAUTHENTICATED ||
         s.error_code() == StatusCode::PERMISSION_DENIED;
}

}  // namespace

CoNavService::CoNavService(session::SessionManager& manager, ServiceHooks hooks,
                           ServiceOptions options)
    : manager_(manager),
      hooks_(std::move(hooks)),
      options_(std::move(options)),
      throttle_(options_.throttle ? options_.throttle : std::make_shared<session::AuthThrottle>()) {
  if (hooks_.on_plan) manager_.set_plan_observer(hooks_.on_plan);
}

CoNavService::~CoNavService() = default;

Status CoNavService::failed(const Status& s) const {
  if (hooks_.on_error) hooks_.on_error(s.error_code());
  return s;
}

void CoNavService::answer(const grpc::CallbackServerContext* ctx, const Status& status,
                          std::function<void(const Status&)> finish) {
  if (!is_auth_failure(status) || shutting_down_) {
    finish(status);
    return;
  }
  const std::string client = session::client_address(ctx->peer(), metadata(ctx, "x-forwarded-for"),
                                                     options_.trusted_proxies);
  const auto delay = throttle_->on_failure(client, session::AuthThrottle::Clock::now());
  if (hooks_.on_auth_failure) hooks_.on_auth_failure(status.error_code(), delay.count() > 0);
  if (delay.count() == 0) {
    finish(status);
  } else {
    delayed_.run_after(delay, [finish = std::move(finish), status] { finish(status); });
  }
}

bool CoNavService::add_watcher() {
  if (++watchers_ <= manager_.params().max_watchers) return true;
  --watchers_;
  return false;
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

void CoNavService::stop_streams_of(const session::Session* session, const Status& status) {
  const std::lock_guard lock(streams_mutex_);
  for (StoppableStream* s : streams_) {
    if (s->session() == session) s->stop(status);
  }
}

std::size_t CoNavService::expire_idle_sessions() {
  const auto expired = manager_.expire_idle();
  for (const auto& s : expired) {
    stop_streams_of(s.get(), Status(StatusCode::CANCELLED, "session '" + s->id() + "' expired"));
  }
  if (!expired.empty() && hooks_.on_sessions) hooks_.on_sessions(manager_.all().size());
  return expired.size();
}

void CoNavService::begin_shutdown() {
  shutting_down_ = true;
  manager_.shutdown();
  delayed_.run_all_now();  // Held-back answers go out now.
  const std::lock_guard lock(streams_mutex_);
  for (StoppableStream* s : streams_) {
    s->stop(Status(StatusCode::UNAVAILABLE, "the server is shutting down"));
  }
}

grpc::ServerUnaryReactor* CoNavService::UploadMap(grpc::CallbackServerContext* ctx,
                                                  const v1::UploadMapRequest* req,
                                                  v1::MapInfo* resp) {
  return unary(*this, ctx, [&] {
    const session::Caller who = caller(*this, ctx);
    const geometry::Map map = convert::from_proto(req->map());
    resp->set_map_id(manager_.maps().upload(map, req->map().name(), who));
    *resp->mutable_map() = convert::to_proto(map, req->map().name());  // No cells back.
  });
}

geometry::Map CoNavService::readable_map(const grpc::CallbackServerContext* ctx,
                                         const std::string& map_id, std::string* name) {
  // A session's holder may read its map; otherwise the API key decides.
  if (!metadata(ctx, "x-conav-token").empty()) {
    const auto s = authorize(*this, ctx, session::Need::kWatch);
    if (s->map_id() != map_id) {
      throw ServiceError(ErrorCode::kPermissionDenied,
                         "a session's token reads only its own map ('" + s->map_id() + "')");
    }
    *name = map_id;
    return s->scenario().map;
  }
  session::MapStore::Entry e = manager_.maps().entry(map_id, caller(*this, ctx));
  *name = e.name;
  return e.map;
}

grpc::ServerUnaryReactor* CoNavService::GetMap(grpc::CallbackServerContext* ctx,
                                               const v1::GetMapRequest* req, v1::MapInfo* resp) {
  return unary(*this, ctx, [&] {
    std::string name;
    const geometry::Map map = readable_map(ctx, req->map_id(), &name);
    resp->set_map_id(req->map_id());
    *resp->mutable_map() = convert::to_proto(map, name);
  });
}

grpc::ServerReadReactor<v1::MapPart>* CoNavService::UploadMapParts(grpc::CallbackServerContext* ctx,
                                                                   v1::MapInfo* resp) {
  return make_upload_map_parts_reactor(*this, ctx, resp);
}

grpc::ServerWriteReactor<v1::MapPart>* CoNavService::GetMapParts(grpc::CallbackServerContext* ctx,
                                                                 const v1::GetMapRequest* req) {
  return make_get_map_parts_reactor(*this, ctx, req);
}

grpc::ServerUnaryReactor* CoNavService::DeleteMap(grpc::CallbackServerContext* ctx,
                                                  const v1::DeleteMapRequest* req,
                                                  v1::DeleteMapResponse*) {
  return unary(*this, ctx, [&] { manager_.maps().remove(req->map_id(), caller(*this, ctx)); });
}

grpc::ServerUnaryReactor* CoNavService::ListMaps(grpc::CallbackServerContext* ctx,
                                                 const v1::ListMapsRequest* req,
                                                 v1::ListMapsResponse* resp) {
  return unary(*this, ctx, [&] {
    const session::MapStore::Page page =
        manager_.maps().list(caller(*this, ctx), req->page_size(), req->page_token());
    for (const auto& e : page.maps) {
      v1::MapInfo* m = resp->add_maps();
      m->set_map_id(e.id);
      *m->mutable_map() = convert::to_proto(e.map, e.name);
    }
    resp->set_next_page_token(page.next_page_token);
  });
}

grpc::ServerUnaryReactor* CoNavService::CreateSession(grpc::CallbackServerContext* ctx,
                                                      const v1::CreateSessionRequest* req,
                                                      v1::CreateSessionResponse* resp) {
  return unary(*this, ctx, [&] {
    const session::Caller who = caller(*this, ctx);
    const session::SessionManager::Created c =
        manager_.create(convert::from_proto(*req, manager_.params()), who);
    resp->set_session_id(c.id);
    resp->set_token(c.token);
    resp->set_watch_token(c.watch_token);
    convert::fill(c.session->info(), resp->mutable_info());
    if (hooks_.on_sessions) hooks_.on_sessions(manager_.all().size());
  });
}

grpc::ServerUnaryReactor* CoNavService::GetSession(grpc::CallbackServerContext* ctx,
                                                   const v1::GetSessionRequest* req,
                                                   v1::SessionInfo* resp) {
  return unary(*this, ctx, [&] {
    convert::fill(authorize(*this, ctx, session::Need::kWatch, req->session_id())->info(), resp);
  });
}

grpc::ServerUnaryReactor* CoNavService::ListSessions(grpc::CallbackServerContext* ctx,
                                                     const v1::ListSessionsRequest*,
                                                     v1::ListSessionsResponse* resp) {
  return unary(*this, ctx, [&] {
    for (const session::SessionInfo& s : manager_.list_info(caller(*this, ctx))) {
      convert::fill(s, resp->add_sessions());
    }
  });
}

grpc::ServerUnaryReactor* CoNavService::CloseSession(grpc::CallbackServerContext* ctx,
                                                     const v1::CloseSessionRequest*,
                                                     v1::CloseSessionResponse*) {
  return unary(*this, ctx, [&] {
    const auto s = manager_.close({metadata(ctx, "x-conav-session"), metadata(ctx, "x-conav-token"),
                                   metadata(ctx, "x-conav-api-key")});
    // Idle streams too: the robot gets its zero twist now, not at its next message.
    stop_streams_of(s.get(), closed_status(*s));
    if (hooks_.on_sessions) hooks_.on_sessions(manager_.all().size());
  });
}

grpc::ServerUnaryReactor* CoNavService::UpdateObstacles(grpc::CallbackServerContext* ctx,
                                                        const v1::UpdateObstaclesRequest* req,
                                                        v1::UpdateObstaclesResponse* resp) {
  return unary(*this, ctx, [&] {
    const auto s = authorize(*this, ctx, session::Need::kDrive);
    convert::DynamicObstacles obs = convert::from_proto(*req);
    if (req->has_scan()) {
      if (!req->sensed()) throw convert::WireError("a scan comes with a sensed set only");
      convert::check(req->scan());
    }
    const std::size_t n = obs.size();
    if (req->sensed()) {
      const std::size_t dropped = s->set_sensed_obstacles(std::move(obs));
      resp->set_count(static_cast<std::uint32_t>(n - dropped));
      resp->set_dropped_as_map(static_cast<std::uint32_t>(dropped));
      if (req->has_scan() && hooks_.on_scan) hooks_.on_scan(*s, req->scan());
    } else {
      resp->set_count(static_cast<std::uint32_t>(n));
      s->set_obstacles(std::move(obs));
    }
  });
}

grpc::ServerUnaryReactor* CoNavService::GetTree(grpc::CallbackServerContext* ctx,
                                                const v1::GetTreeRequest* req,
                                                v1::TreeResponse* resp) {
  return unary(*this, ctx, [&] {
    const auto s = authorize(*this, ctx, session::Need::kWatch, req->session_id());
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

grpc::ServerReadReactor<v1::CameraFrame>* CoNavService::Camera(grpc::CallbackServerContext* ctx,
                                                               v1::CameraSummary* summary) {
  return make_camera_reactor(*this, ctx, summary);
}

grpc::ServerWriteReactor<v1::CameraFrame>* CoNavService::WatchCamera(
    grpc::CallbackServerContext* ctx, const v1::WatchCameraRequest* req) {
  return make_watch_camera_reactor(*this, ctx, req);
}

grpc::ServerWriteReactor<v1::SessionSnapshot>* CoNavService::Watch(grpc::CallbackServerContext* ctx,
                                                                   const v1::WatchRequest* req) {
  return make_watch_reactor(*this, ctx, req);
}

}  // namespace conav::service
