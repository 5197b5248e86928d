#pragma once

#include <grpcpp/grpcpp.h>

#include "conav/v1/conav.grpc.pb.h"
#include "server/service/conav_service.h"

namespace conav::service {

/// The stream handlers, each in a file of its own; every one deletes itself in OnDone.

/// Pilot: one GuidanceReply per command, in order.
grpc::ServerBidiReactor<v1::PilotCommand, v1::GuidanceReply>* make_pilot_reactor(
    CoNavService& svc, grpc::CallbackServerContext* ctx);
/// Robot: one DriveCommand per robot state; a zero twist before any end the server decides.
grpc::ServerBidiReactor<v1::RobotState, v1::DriveCommand>* make_robot_reactor(
    CoNavService& svc, grpc::CallbackServerContext* ctx);
/// Watch: snapshots on an alarm at the requested rate.
grpc::ServerWriteReactor<v1::SessionSnapshot>* make_watch_reactor(CoNavService& svc,
                                                                  grpc::CallbackServerContext* ctx,
                                                                  const v1::WatchRequest* req);

/// Camera: the robot's frames into the session's slot (CameraSlots).
grpc::ServerReadReactor<v1::CameraFrame>* make_camera_reactor(CoNavService& svc,
                                                              grpc::CallbackServerContext* ctx,
                                                              v1::CameraSummary* summary);
/// WatchCamera: the session's latest frame, each once.
grpc::ServerWriteReactor<v1::CameraFrame>* make_watch_camera_reactor(
    CoNavService& svc, grpc::CallbackServerContext* ctx, const v1::WatchCameraRequest* req);

/// UploadMapParts: gathers a map's parts, then stores it as UploadMap does.
grpc::ServerReadReactor<v1::MapPart>* make_upload_map_parts_reactor(
    CoNavService& svc, grpc::CallbackServerContext* ctx, v1::MapInfo* resp);
/// GetMapParts: the map, then its grid's cells, a part at a time.
grpc::ServerWriteReactor<v1::MapPart>* make_get_map_parts_reactor(CoNavService& svc,
                                                                  grpc::CallbackServerContext* ctx,
                                                                  const v1::GetMapRequest* req);

}  // namespace conav::service
