// UploadMapParts and GetMapParts: a map whose grid is larger than one gRPC message (16 MiB
// for 4,000 x 4,000 cells against a default limit of 4 MiB) travels as a header part and runs
// of at most kMaxMapPartCells cells.
#include <algorithm>
#include <memory>
#include <string>

#include "proto/convert/geometry_wire.h"
#include "proto/convert/wire_error.h"
#include "proto/convert/wire_limits.h"
#include "server/core/geometry/distance_field.h"
#include "server/service/reactors.h"
#include "server/service/session_stream.h"
#include "server/service/status.h"

namespace conav::service {
namespace {

using grpc::Status;
using grpc::StatusCode;

Status invalid(const std::string& what) { return Status(StatusCode::INVALID_ARGUMENT, what); }

class UploadMapPartsReactor final : public grpc::ServerReadReactor<v1::MapPart> {
 public:
  UploadMapPartsReactor(CoNavService& svc, grpc::CallbackServerContext* ctx, v1::MapInfo* resp)
      : svc_(svc), resp_(resp) {
    try {
      who_ = caller(svc_, ctx);
    } catch (const session::ServiceError& e) {
      svc_.answer(ctx, svc_.failed(to_status(e)), [this](const Status& st) { Finish(st); });
      return;
    }
    StartRead(&part_);
  }

  void OnReadDone(bool ok) override {
    if (!ok) {  // The client has sent its last part.
      store();
      return;
    }
    if (const std::optional<Status> bad = take(part_)) {
      Finish(svc_.failed(*bad));
      return;
    }
    StartRead(&part_);
  }

  void OnDone() override { delete this; }

 private:
  /// Takes one part in; the status to end with when it cannot be used.
  std::optional<Status> take(v1::MapPart& part) {
    if (first_) {
      first_ = false;
      if (!part.has_map()) return invalid("the first MapPart must hold the map");
      header_ = std::move(*part.mutable_map());
      if (header_.has_grid()) {
        std::uint64_t n = 0;
        try {  // Before reserving room for the cells.
          n = geometry::checked_grid_cells(header_.grid().width(), header_.grid().height());
        } catch (const std::invalid_argument& e) {
          return invalid(e.what());
        }
        expected_ = n;
        cells_ = std::move(*header_.mutable_grid()->mutable_cells());
        cells_.reserve(n);
      }
    } else if (part.has_map()) {
      return invalid("only the first MapPart holds the map");
    }
    if (part.cells().size() > convert::kMaxMapPartCells) {
      return invalid("a MapPart holds at most " + std::to_string(convert::kMaxMapPartCells) +
                     " cells, got " + std::to_string(part.cells().size()));
    }
    if (!part.cells().empty() && !header_.has_grid()) {
      return invalid("MapPart cells sent for a map without a grid");
    }
    if (cells_.size() + part.cells().size() > expected_) {
      return invalid("map.grid: more cells sent than its " + std::to_string(expected_));
    }
    cells_ += part.cells();
    return std::nullopt;
  }

  void store() {
    Status status = Status::OK;
    try {
      if (first_) throw convert::WireError("no MapPart sent: the first must hold the map");
      const geometry::Map map = convert::from_proto(header_, cells_);
      cells_.clear();
      cells_.shrink_to_fit();
      resp_->set_map_id(svc_.manager().maps().upload(map, header_.name(), who_));
      *resp_->mutable_map() = convert::to_proto(map, header_.name());
    } catch (const session::ServiceError& e) {
      status = svc_.failed(to_status(e));
    } catch (const convert::WireError& e) {
      status = svc_.failed(invalid(e.what()));
    } catch (const std::exception& e) {
      status = svc_.failed(Status(StatusCode::INTERNAL, e.what()));
    }
    Finish(status);
  }

  CoNavService& svc_;
  v1::MapInfo* resp_;
  session::Caller who_;
  v1::MapPart part_;
  bool first_ = true;
  v1::Map header_;
  std::string cells_;
  std::uint64_t expected_ = 0;
};

/// Writes one part at a time, from OnWriteDone; the map (and its field) is held until the end.
class GetMapPartsReactor final : public grpc::ServerWriteReactor<v1::MapPart> {
 public:
  GetMapPartsReactor(CoNavService& svc, grpc::CallbackServerContext* ctx,
                     const v1::GetMapRequest* req)
      : svc_(svc) {
    std::string name;
    try {
      map_ = svc_.readable_map(ctx, req->map_id(), &name);
    } catch (const session::ServiceError& e) {
      svc_.answer(ctx, svc_.failed(to_status(e)), [this](const Status& st) { Finish(st); });
      return;
    }
    part_.set_map_id(req->map_id());
    *part_.mutable_map() = convert::to_proto(map_, name);
    StartWrite(&part_);
  }

  void OnWriteDone(bool ok) override {
    const std::size_t total = map_.grid ? map_.grid->grid().cells.size() : 0;
    if (!ok || sent_ == total) {
      Finish(Status::OK);  // Done, or the client went away.
      return;
    }
    const std::size_t n = std::min(convert::kMaxMapPartCells, total - sent_);
    part_.Clear();
    part_.set_cells(map_.grid->grid().cells.data() + sent_, n);
    sent_ += n;
    StartWrite(&part_);
  }

  void OnDone() override { delete this; }

 private:
  CoNavService& svc_;
  geometry::Map map_;
  v1::MapPart part_;
  std::size_t sent_ = 0;
};

}  // namespace

grpc::ServerReadReactor<v1::MapPart>* make_upload_map_parts_reactor(
    CoNavService& svc, grpc::CallbackServerContext* ctx, v1::MapInfo* resp) {
  return new UploadMapPartsReactor(svc, ctx, resp);
}

grpc::ServerWriteReactor<v1::MapPart>* make_get_map_parts_reactor(CoNavService& svc,
                                                                  grpc::CallbackServerContext* ctx,
                                                                  const v1::GetMapRequest* req) {
  return new GetMapPartsReactor(svc, ctx, req);
}

}  // namespace conav::service
