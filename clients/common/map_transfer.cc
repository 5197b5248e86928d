#include "clients/common/map_transfer.h"

#include <algorithm>
#include <stdexcept>

#include "clients/common/connection.h"
#include "proto/convert/geometry_wire.h"
#include "proto/convert/wire_limits.h"
#include "server/core/geometry/distance_field.h"

namespace conav::clients {
namespace {

void check(const grpc::Status& s) {
  if (!s.ok()) throw std::runtime_error(describe(s));
}

}  // namespace

v1::MapInfo upload_map(v1::CoNav::Stub& stub, grpc::ClientContext& ctx, const geometry::Map& map,
                       const std::string& name) {
  v1::MapInfo info;
  const auto writer = stub.UploadMapParts(&ctx, &info);
  v1::MapPart part;
  *part.mutable_map() = convert::to_proto(map, name);
  bool open = writer->Write(part);
  if (map.grid) {
    const auto& cells = map.grid->grid().cells;
    for (std::size_t at = 0; open && at < cells.size(); at += convert::kMaxMapPartCells) {
      part.Clear();
      const std::size_t n = std::min(convert::kMaxMapPartCells, cells.size() - at);
      part.set_cells(cells.data() + at, n);
      open = writer->Write(part);
    }
  }
  writer->WritesDone();  // A refusal mid-way closed the stream: Finish gives its status.
  check(writer->Finish());
  return info;
}

geometry::Map download_map(v1::CoNav::Stub& stub, grpc::ClientContext& ctx,
                           const std::string& map_id, std::string* name) {
  v1::GetMapRequest req;
  req.set_map_id(map_id);
  const auto reader = stub.GetMapParts(&ctx, req);
  v1::MapPart part;
  v1::Map header;
  std::string cells;
  bool first = true;
  while (reader->Read(&part)) {
    if (first) {
      header = part.map();
      cells.reserve(header.grid().cell_count());
      first = false;
    }
    cells += part.cells();
  }
  check(reader->Finish());
  if (first) throw std::runtime_error("GetMapParts sent no part");
  if (name) *name = header.name();
  return convert::from_proto(header, cells);
}

}  // namespace conav::clients
