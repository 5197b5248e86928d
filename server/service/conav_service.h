#pragma once

#include <atomic>
#include <functional>
#include <mutex>
#include <set>
#include <string_view>

#include <grpcpp/grpcpp.h>

#include "conav/v1/conav.grpc.pb.h"
#include "server/service/camera_slots.h"
#include "server/service/delayed_calls.h"
#include "server/session/auth_throttle.h"
#include "server/session/session_manager.h"

namespace conav::service {

/// Counters the service reports (Prometheus in the server; nothing in tests).
struct ServiceHooks {
  std::function<void(double compute_us)> on_pilot_command;
  std::function<void(grpc::StatusCode)> on_error;
  std::function<void(std::size_t sessions)> on_sessions;
  std::function<void(double plan_time_s, bool solved)> on_plan;
  /// An UNAUTHENTICATED or PERMISSION_DENIED answer, and whether it was held back.
  std::function<void(grpc::StatusCode, bool throttled)> on_auth_failure;
  /// A streamed message refused: its stream ("pilot", "robot") and reason ("non_finite",
  /// "out_of_range"; "robot_lost" for a pilot command answered without guidance).
  std::function<void(std::string_view stream, std::string_view reason)> on_rejected;
  /// Every pilot command with the reply it got, and every robot state with its drive
  /// command, as they leave (for recordings). Runs on the stream's thread: it must only copy
  /// and hand over, never wait.
  std::function<void(const session::Session&, const v1::PilotCommand&, const v1::GuidanceReply&)>
      on_pilot_exchange;
  std::function<void(const session::Session&, const v1::RobotState&, const v1::DriveCommand&)>
      on_robot_exchange;
  /// A robot's laser scan, checked, as its UpdateObstacles is accepted (on gRPC's thread, as
  /// above: copy and hand over only).
  std::function<void(const session::Session&, const v1::LaserScan&)> on_scan;
  /// A camera frame the session keeps, as its Camera stream takes it (gRPC's thread; the
  /// frame is the slot's own, shared: read it, never wait).
  std::function<void(const session::Session&, const v1::CameraFrame&)> on_camera;
};

/// How the service treats its callers.
struct ServiceOptions {
  /// Peers (addresses, no port) whose x-forwarded-for names the real client, for throttling.
  std::vector<std::string> trusted_proxies;
  /// The throttle of authentication failures, shared with the server's other doors (the
  /// operator page); the service makes one of its own when none is given.
  std::shared_ptr<session::AuthThrottle> throttle;
};

/// A stream the service can end from outside its own callbacks (at shutdown).
class StoppableStream {
 public:
  virtual ~StoppableStream() = default;
  /// Ends the stream with `status`; a robot stream first sends a zero twist.
  virtual void stop(const grpc::Status& status) = 0;
  /// The session it serves.
  virtual const session::Session* session() const = 0;
};

/// conav.v1.CoNav on gRPC's callback API: a thin translation over the SessionManager.
/// Stream handlers run guidance (microseconds) on gRPC's threads and never plan.
class CoNavService final : public v1::CoNav::CallbackService {
 public:
  explicit CoNavService(session::SessionManager& manager, ServiceHooks hooks = {},
                        ServiceOptions options = {});
  ~CoNavService() override;

  grpc::ServerUnaryReactor* UploadMap(grpc::CallbackServerContext* ctx,
                                      const v1::UploadMapRequest* req, v1::MapInfo* resp) override;
  grpc::ServerUnaryReactor* GetMap(grpc::CallbackServerContext* ctx, const v1::GetMapRequest* req,
                                   v1::MapInfo* resp) override;
  grpc::ServerReadReactor<v1::MapPart>* UploadMapParts(grpc::CallbackServerContext* ctx,
                                                       v1::MapInfo* resp) override;
  grpc::ServerWriteReactor<v1::MapPart>* GetMapParts(grpc::CallbackServerContext* ctx,
                                                     const v1::GetMapRequest* req) override;
  grpc::ServerUnaryReactor* DeleteMap(grpc::CallbackServerContext* ctx,
                                      const v1::DeleteMapRequest* req,
                                      v1::DeleteMapResponse* resp) override;
  grpc::ServerUnaryReactor* ListMaps(grpc::CallbackServerContext* ctx,
                                     const v1::ListMapsRequest* req,
                                     v1::ListMapsResponse* resp) override;
  grpc::ServerUnaryReactor* CreateSession(grpc::CallbackServerContext* ctx,
                                          const v1::CreateSessionRequest* req,
                                          v1::CreateSessionResponse* resp) override;
  grpc::ServerUnaryReactor* GetSession(grpc::CallbackServerContext* ctx,
                                       const v1::GetSessionRequest* req,
                                       v1::SessionInfo* resp) override;
  grpc::ServerUnaryReactor* ListSessions(grpc::CallbackServerContext* ctx,
                                         const v1::ListSessionsRequest* req,
                                         v1::ListSessionsResponse* resp) override;
  grpc::ServerUnaryReactor* CloseSession(grpc::CallbackServerContext* ctx,
                                         const v1::CloseSessionRequest* req,
                                         v1::CloseSessionResponse* resp) override;
  grpc::ServerUnaryReactor* UpdateObstacles(grpc::CallbackServerContext* ctx,
                                            const v1::UpdateObstaclesRequest* req,
                                            v1::UpdateObstaclesResponse* resp) override;
  grpc::ServerUnaryReactor* GetTree(grpc::CallbackServerContext* ctx, const v1::GetTreeRequest* req,
                                    v1::TreeResponse* resp) override;
  grpc::ServerBidiReactor<v1::PilotCommand, v1::GuidanceReply>* Pilot(
      grpc::CallbackServerContext* ctx) override;
  grpc::ServerBidiReactor<v1::RobotState, v1::DriveCommand>* Robot(
      grpc::CallbackServerContext* ctx) override;
  grpc::ServerWriteReactor<v1::SessionSnapshot>* Watch(grpc::CallbackServerContext* ctx,
                                                       const v1::WatchRequest* req) override;
  grpc::ServerReadReactor<v1::CameraFrame>* Camera(grpc::CallbackServerContext* ctx,
                                                   v1::CameraSummary* summary) override;
  grpc::ServerWriteReactor<v1::CameraFrame>* WatchCamera(
      grpc::CallbackServerContext* ctx, const v1::WatchCameraRequest* req) override;

  /// Refuses new sessions, sends every robot a zero twist and ends every stream with
  /// UNAVAILABLE. Call before grpc::Server::Shutdown.
  void begin_shutdown();
  /// Ends the sessions that have been idle past their time (SessionManager::expire_idle),
  /// and their streams; returns how many. The server calls it every second.
  std::size_t expire_idle_sessions();
  /// Streams open now.
  std::size_t open_streams() const;

  // For the reactors.
  void add_stream(StoppableStream* s);
  void remove_stream(StoppableStream* s);
  bool shutting_down() const { return shutting_down_; }
  /// Counts a new Watch stream against server.max_watchers; false (not counted) when full.
  bool add_watcher();
  void remove_watcher() { --watchers_; }
  session::SessionManager& manager() { return manager_; }
  CameraSlots& cameras() { return cameras_; }
  /// Map `map_id` if the call may read it: a session's token (or watch token) reads its
  /// session's map, an API key the maps it may use.
  /// @throws session::ServiceError (kNotFound, kPermissionDenied, authentication).
  /// Its name too: the uploader's, or for a session's token the map's id.
  geometry::Map readable_map(const grpc::CallbackServerContext* ctx, const std::string& map_id,
                             std::string* name);
  const ServiceHooks& hooks() const { return hooks_; }
  /// Reports an error status to the hooks and returns it.
  grpc::Status failed(const grpc::Status& s) const;
  /// Answers a failed call with `finish(status)`: at once, or, for an authentication failure
  /// from a client that keeps failing, later (from another thread; see session::AuthThrottle).
  void answer(const grpc::CallbackServerContext* ctx, const grpc::Status& status,
              std::function<void(const grpc::Status&)> finish);
  /// Ends every stream of `s` with `status` (robots get a zero twist first).
  void stop_streams_of(const session::Session* s, const grpc::Status& status);

 private:
  session::SessionManager& manager_;
  CameraSlots cameras_;
  ServiceHooks hooks_;
  ServiceOptions options_;
  std::shared_ptr<session::AuthThrottle> throttle_;
  DelayedCalls delayed_;
  std::atomic<bool> shutting_down_{false};
  std::atomic<std::size_t> watchers_{0};
  mutable std::mutex streams_mutex_;
  std::set<StoppableStream*> streams_;
};

}  // namespace conav::service
