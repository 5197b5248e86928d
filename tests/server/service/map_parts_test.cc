// Grid maps on the wire: up and down in parts on a real gRPC server over loopback, with the
// channel's default limits (4 MiB a message), and sessions on them.
#include <chrono>
#include <numeric>

#include <gmock/gmock.h>
#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>

#include "clients/common/map_transfer.h"
#include "proto/convert/geometry_wire.h"
#include "proto/convert/wire_limits.h"
#include "server/core/geometry/distance_field.h"
#include "server/core/planning/plan_tree.h"
#include "server/service/conav_service.h"

namespace conav::service {
namespace {

using ::testing::HasSubstr;
using namespace std::chrono_literals;

/// An office floor: outer walls, a wall across at x = width / 2 with a 1 m door, unknown
/// beyond the walls' outside row.
geometry::Map office(std::uint32_t width, std::uint32_t height, double resolution_m = 0.05) {
  geometry::OccupancyGrid g;
  g.width = width;
  g.height = height;
  g.resolution_m = resolution_m;
  g.origin = {-0.5, -0.5, 0.0};
  g.cells.assign(std::size_t{width} * height, 0);
  const auto door = static_cast<std::uint32_t>(1.0 / resolution_m);
  for (std::uint32_t y = 0; y < height; ++y) {
    for (std::uint32_t x = 0; x < width; ++x) {
      const bool outer = x <= 1 || y <= 1 || x >= width - 2 || y >= height - 2;
      const bool middle = x == width / 2 && (y < height / 2 || y > height / 2 + door);
      if (outer || middle) g.cells[g.index(x, y)] = 100;
      if (x == 0 || y == 0) g.cells[g.index(x, y)] = geometry::OccupancyGrid::kUnknown;
    }
  }
  geometry::Map m;
  m.grid = std::make_shared<geometry::DistanceField>(std::move(g));
  m.bounds = m.grid->grid().extent();
  return m;
}

class MapPartsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    planning::silence_planner_info_logs();
    session::ServerParams p;
    p.planner.max_nodes = 600;
    p.planner_threads = 1;
    manager_ = std::make_unique<session::SessionManager>(p, clock_, session::ApiKeys::open());
    service_ = std::make_unique<CoNavService>(*manager_);
    grpc::ServerBuilder b;  // gRPC's default limits on both sides.
    b.AddListeningPort("127.0.0.1:0", grpc::InsecureServerCredentials(), &port_);
    b.RegisterService(service_.get());
    server_ = b.BuildAndStart();
    ASSERT_NE(port_, 0);
    stub_ = v1::CoNav::NewStub(grpc::CreateChannel("127.0.0.1:" + std::to_string(port_),
                                                   grpc::InsecureChannelCredentials()));
  }
  void TearDown() override {
    service_->begin_shutdown();
    server_->Shutdown(std::chrono::system_clock::now() + 2s);
  }

  /// Sends `parts` to UploadMapParts; the status.
  grpc::Status send(const std::vector<v1::MapPart>& parts, v1::MapInfo* info = nullptr) {
    grpc::ClientContext ctx;
    v1::MapInfo ignored;
    const auto w = stub_->UploadMapParts(&ctx, info ? info : &ignored);
    for (const v1::MapPart& p : parts) {
      if (!w->Write(p)) break;
    }
    w->WritesDone();
    return w->Finish();
  }
  std::size_t maps_held() { return manager_->maps().uploaded(); }

  session::ManualClock clock_;
  std::unique_ptr<session::SessionManager> manager_;
  std::unique_ptr<CoNavService> service_;
  std::unique_ptr<grpc::Server> server_;
  int port_ = 0;
  std::unique_ptr<v1::CoNav::Stub> stub_;
};

TEST_F(MapPartsTest, A4000By4000GridGoesUpAndComesBackCellForCellWithDefaultLimits) {
  const geometry::Map m = office(4000, 4000);
  const auto& cells = m.grid->grid().cells;
  grpc::ClientContext up;
  const v1::MapInfo info = clients::upload_map(*stub_, up, m, "big office");
  ASSERT_FALSE(info.map_id().empty());
  EXPECT_EQ(info.map().grid().cell_count(), 16'000'000u);
  EXPECT_TRUE(info.map().grid().cells().empty()) << "replies carry no cells";
  EXPECT_EQ(info.map().grid().width(), 4000u);

  // GetMap's reply is the header alone; GetMapParts streams the cells in parts of 1 MiB.
  grpc::ClientContext get_ctx;
  v1::GetMapRequest req;
  req.set_map_id(info.map_id());
  v1::MapInfo got;
  ASSERT_TRUE(stub_->GetMap(&get_ctx, req, &got).ok());
  EXPECT_LT(got.ByteSizeLong(), 1024u);
  grpc::ClientContext parts_ctx;
  const auto reader = stub_->GetMapParts(&parts_ctx, req);
  v1::MapPart part;
  std::string back;
  std::size_t parts = 0;
  while (reader->Read(&part)) {
    EXPECT_LE(part.cells().size(), convert::kMaxMapPartCells);
    if (parts++ == 0) {
      EXPECT_EQ(part.map_id(), info.map_id());
      EXPECT_EQ(part.map().name(), "big office");
      EXPECT_EQ(part.map().grid().resolution_m(), 0.05);
    }
    back += part.cells();
  }
  ASSERT_TRUE(reader->Finish().ok());
  EXPECT_EQ(parts, 1 + (16'000'000 + convert::kMaxMapPartCells - 1) / convert::kMaxMapPartCells);
  ASSERT_EQ(back.size(), cells.size());
  EXPECT_TRUE(std::vector<std::uint8_t>(back.begin(), back.end()) == cells) << "cell for cell";
}

TEST_F(MapPartsTest, ASessionOnAnUploadedGridIsGuardedByItsWalls) {
  const geometry::Map m = office(400, 200);  // 20 m x 10 m, the wall at x = 9.5 m.
  grpc::ClientContext up;
  const std::string id = clients::upload_map(*stub_, up, m, "office").map_id();
  grpc::ClientContext back_ctx;
  std::string name;
  const geometry::Map back = clients::download_map(*stub_, back_ctx, id, &name);
  EXPECT_EQ(name, "office");
  EXPECT_EQ(back.grid->grid().cells, m.grid->grid().cells);

  v1::CreateSessionRequest req;
  req.set_map_id(id);
  req.mutable_start()->set_x_m(9.0);  // Half a metre from the wall's face.
  req.mutable_start()->set_y_m(2.0);
  req.mutable_goal()->set_x_m(15.0);
  req.mutable_goal()->set_y_m(7.0);
  req.mutable_planner()->set_clearance_m(0.2);
  grpc::ClientContext create_ctx;
  v1::CreateSessionResponse s;
  ASSERT_TRUE(stub_->CreateSession(&create_ctx, req, &s).ok());

  grpc::ClientContext watch_ctx;
  watch_ctx.AddMetadata("x-conav-session", s.session_id());
  watch_ctx.AddMetadata("x-conav-token", s.watch_token());
  v1::WatchRequest w;
  const auto snapshots = stub_->Watch(&watch_ctx, w);
  v1::SessionSnapshot snap;
  ASSERT_TRUE(snapshots->Read(&snap));
  // The wall's cells span x in [9.5, 9.55): the robot's centre is 0.5 m from it.
  EXPECT_NEAR(snap.clearance_m(), 0.5, 0.08) << "the grid's wall, not the bounds 9.5 m away";
  watch_ctx.TryCancel();
  while (snapshots->Read(&snap)) {
  }
  (void)snapshots->Finish();

  req.mutable_start()->set_x_m(9.52);  // In the wall.
  grpc::ClientContext bad_ctx;
  const grpc::Status st = stub_->CreateSession(&bad_ctx, req, &s);
  EXPECT_EQ(st.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(st.error_message(), HasSubstr("start"));
}

TEST_F(MapPartsTest, BadPartsAreRefusedNamingWhatIsWrongAndNothingIsStored) {
  const geometry::Map m = office(40, 20, 0.25);
  v1::MapPart head;
  *head.mutable_map() = convert::to_proto(m, "small");
  const std::string cells(m.grid->grid().cells.begin(), m.grid->grid().cells.end());
  v1::MapPart body;
  body.set_cells(cells);
  const auto refused = [&](std::vector<v1::MapPart> parts, const std::string& says) {
    const grpc::Status s = send(parts);
    EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << says;
    EXPECT_THAT(s.error_message(), HasSubstr(says));
  };
  refused({body}, "the first MapPart must hold the map");
  refused({head, head}, "only the first MapPart holds the map");
  refused({head, body, body}, "more cells sent than its 800");
  v1::MapPart half;
  half.set_cells(cells.substr(0, 400));
  refused({head, half}, "400 cells sent, but 40 x 20 needs 800");
  v1::MapPart bad_value = body;
  (*bad_value.mutable_cells())[41] = static_cast<char>(150);
  refused({head, bad_value}, "cell (1, 1) holds 150");
  v1::MapPart huge = head;
  huge.mutable_map()->mutable_grid()->set_width(5000);
  huge.mutable_map()->mutable_grid()->set_height(5000);
  refused({huge}, "past the limit");
  v1::MapPart nan = head;
  nan.mutable_map()->mutable_grid()->set_resolution_m(NAN);
  refused({nan, body}, "resolution");
  v1::MapPart too_big;
  too_big.set_cells(std::string(convert::kMaxMapPartCells + 1, '\0'));
  refused({head, too_big}, "at most 1048576 cells");
  refused({}, "no MapPart sent");
  EXPECT_EQ(maps_held(), 0u) << "nothing stored";

  v1::MapInfo info;  // And the same parts in order are taken.
  ASSERT_TRUE(send({head, half, half}, &info).ok());
  EXPECT_EQ(maps_held(), 1u);
  EXPECT_EQ(info.map().grid().cell_count(), 800u);
}

TEST_F(MapPartsTest, SmallGridsGoUpInlineToo) {
  const geometry::Map m = office(40, 20, 0.25);
  v1::UploadMapRequest req;
  *req.mutable_map() = convert::to_proto_with_cells(m, "inline");
  grpc::ClientContext ctx;
  v1::MapInfo info;
  ASSERT_TRUE(stub_->UploadMap(&ctx, req, &info).ok());
  EXPECT_TRUE(info.map().grid().cells().empty());
  grpc::ClientContext get;
  EXPECT_EQ(clients::download_map(*stub_, get, info.map_id()).grid->grid().cells,
            m.grid->grid().cells);
}

}  // namespace
}  // namespace conav::service
