// The Foxglove endpoint on loopback, spoken to with Beast's own WebSocket client: the
// handshake under each subprotocol name, serverInfo and advertise, a session's channels
// coming and going with it, subscriptions and their binary frames, decoded.
#include "server/foxglove/foxglove_server.h"

#include <chrono>
#include <cmath>
#include <limits>
#include <thread>

#include <gtest/gtest.h>
#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/websocket.hpp>
#include <nlohmann/json.hpp>

#include "foxglove/CompressedImage.pb.h"
#include "foxglove/LaserScan.pb.h"
#include "foxglove/PoseInFrame.pb.h"
#include "foxglove/SceneUpdate.pb.h"
#include "server/core/planning/plan_tree.h"
#include "server/session/clock.h"

namespace conav::foxglove_ws {
namespace {

namespace beast = boost::beast;
namespace websocket = beast::websocket;
namespace net = boost::asio;
using tcp = net::ip::tcp;
using nlohmann::json;

struct Fixture {
  session::SteadyClock clock;
  session::ServerParams params = [] {
    session::ServerParams p;
    p.planner.max_nodes = 300;
    return p;
  }();
  session::SessionManager manager{params, clock, session::ApiKeys::open()};
  FoxgloveServer server{{"127.0.0.1:0", 50.0, 4, 256, "conav-server test"}, manager};
  Fixture() { planning::silence_planner_info_logs(); }

  session::SessionManager::Created session() {
    session::SessionRequest r;
    r.map_id = "default";
    const geometry::Scenario s = geometry::builtin_scenario("default");
    r.start = s.start;
    r.goal = s.goal;
    r.planner = params.planner;
    r.guidance = params.guidance;
    return manager.create(r);
  }
};

/// A client of the endpoint: one message at a time, each read bounded in time.
struct Client {
  net::io_context ioc;
  websocket::stream<beast::tcp_stream> ws{ioc};
  std::string subprotocol;

  Client(int port, const std::string& offered) {
    beast::get_lowest_layer(ws).connect(
        tcp::endpoint(net::ip::make_address("127.0.0.1"), static_cast<unsigned short>(port)));
    ws.set_option(websocket::stream_base::decorator([offered](websocket::request_type& req) {
      req.set(beast::http::field::sec_websocket_protocol, offered);
    }));
    websocket::response_type res;
    ws.handshake(res, "127.0.0.1", "/");
    subprotocol = std::string(res[beast::http::field::sec_websocket_protocol]);
  }
  /// The next message: text as it is, binary with a leading '\x01'...; "" after 10 s.
  std::pair<bool, std::string> next() {
    beast::get_lowest_layer(ws).expires_after(std::chrono::seconds(10));
    beast::flat_buffer b;
    beast::error_code ec;
    ws.read(b, ec);
    if (ec) return {false, ""};
    return {ws.got_text(), beast::buffers_to_string(b.data())};
  }
  json next_json(const std::string& op) {
    for (int i = 0; i < 200; ++i) {
      auto [text, m] = next();
      if (m.empty()) break;
      if (!text) continue;
      json j = json::parse(m);
      if (j["op"] == op) return j;
    }
    ADD_FAILURE() << "no " << op;
    return json::object();
  }
  /// The next binary frame for `sub`: its payload and timestamp.
  std::pair<std::string, std::uint64_t> next_frame(std::uint32_t sub) {
    for (int i = 0; i < 200; ++i) {
      auto [text, m] = next();
      if (m.empty()) break;
      if (text || m.size() < 13 || m[0] != '\x01') continue;
      std::uint32_t id = 0;
      std::uint64_t ns = 0;
      for (int k = 0; k < 4; ++k)
        id |= static_cast<std::uint32_t>(static_cast<unsigned char>(m[1 + k])) << (8 * k);
      for (int k = 0; k < 8; ++k)
        ns |= static_cast<std::uint64_t>(static_cast<unsigned char>(m[5 + k])) << (8 * k);
      if (id == sub) return {m.substr(13), ns};
    }
    ADD_FAILURE() << "no frame for subscription " << sub;
    return {"", 0};
  }
  void send(const json& j) { ws.write(net::buffer(j.dump())); }
};

TEST(FoxgloveServerTest, EitherSubprotocolGetsServerInfoThenTheChannelsAdvertised) {
  Fixture f;
  for (const std::string name : {"foxglove.websocket.v1", "foxglove.sdk.v1"}) {
    Client c(f.server.port(), "something.else, " + name);
    EXPECT_EQ(c.subprotocol, name) << "the server picks the one it speaks";
    const json info = c.next_json("serverInfo");
    EXPECT_EQ(info["name"], "conav-server test");
    EXPECT_TRUE(info["capabilities"].empty());
    const json ad = c.next_json("advertise");
    ASSERT_EQ(ad["channels"].size(), 1u) << "no session yet: /tf alone";
    EXPECT_EQ(ad["channels"][0]["topic"], "/tf");
    EXPECT_EQ(ad["channels"][0]["schemaName"], "foxglove.FrameTransforms");
    EXPECT_EQ(ad["channels"][0]["encoding"], "protobuf");
  }
  EXPECT_THROW(Client(f.server.port(), "foxglove.websocket.v2"), boost::system::system_error);
  // A setting it cannot listen on is one clear error, naming the key.
  for (const char* bad : {"127.0.0.1:99999", "127.0.0.1", "nowhere:8765"}) {
    try {
      FoxgloveServer other({bad}, f.manager);
      ADD_FAILURE() << bad << " was taken";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("foxglove_listen"), std::string::npos) << e.what();
    }
  }
}

TEST(FoxgloveServerTest, ASessionsChannelsComeAndGoWithItAndCarryItsPoseAndScene) {
  Fixture f;
  Client c(f.server.port(), "foxglove.websocket.v1");
  c.next_json("advertise");
  const auto created = f.session();
  const std::string id = created.session->id();
  const json ad = c.next_json("advertise");
  std::map<std::string, std::uint32_t> ids;
  for (const json& ch : ad["channels"]) ids[ch["topic"]] = ch["id"];
  ASSERT_EQ(ids.size(), 7u) << ad.dump();
  const std::string base = "/conav/" + id + "/";
  ASSERT_TRUE(ids.contains(base + "robot") && ids.contains(base + "scene"));

  c.send(
      {{"op", "subscribe"}, {"subscriptions", {{{"id", 7}, {"channelId", ids[base + "scene"]}}}}});
  const auto [scene_bytes, scene_ns] = c.next_frame(7);
  foxglove::SceneUpdate scene;
  ASSERT_TRUE(scene.ParseFromString(scene_bytes));
  std::set<std::string> entities;
  for (const auto& e : scene.entities()) entities.insert(e.id());
  EXPECT_TRUE(entities.contains(id + "/map"));
  EXPECT_TRUE(entities.contains(id + "/live"));
  EXPECT_GT(scene_ns, 1'700'000'000'000'000'000u) << "Unix time, ns";
  const auto& map = *std::find_if(scene.entities().begin(), scene.entities().end(),
                                  [&](const auto& e) { return e.id() == id + "/map"; });
  EXPECT_EQ(map.cylinders_size(),
            static_cast<int>(created.session->scenario().map.obstacles.size()));
  EXPECT_EQ(map.frame_id(), "map");

  c.send({{"op", "subscribe"},
          {"subscriptions",
           {{{"id", 8}, {"channelId", ids[base + "robot"]}},
            {{"id", 9}, {"channelId", ids[base + "scan"]}},
            {{"id", 10}, {"channelId", ids[base + "camera"]}}}}});
  foxglove::PoseInFrame pose;
  ASSERT_TRUE(pose.ParseFromString(c.next_frame(8).first));
  EXPECT_EQ(pose.frame_id(), "map");
  EXPECT_NEAR(pose.pose().position().x(), created.session->scenario().start.x, 1e-9);

  // Subscribed (the pose came after it): a robot's scan comes on the session's scan channel,
  // in the map from where the laser was, a beam that is no return as +inf.
  v1::LaserScan sent;
  sent.set_stamp_s(1.7e9);
  sent.mutable_laser_pose()->set_x_m(2.0);
  sent.mutable_laser_pose()->set_theta_rad(0.5);
  sent.set_angle_min_rad(-1.0);
  sent.set_angle_increment_rad(0.5);
  sent.set_range_min_m(0.1);
  sent.set_range_max_m(8.0);
  for (float r : {1.0f, 9.0f, 0.05f, std::numeric_limits<float>::quiet_NaN(), 3.0f})
    sent.add_ranges_m(r);
  f.server.on_scan(*created.session, sent);
  foxglove::LaserScan scan;
  ASSERT_TRUE(scan.ParseFromString(c.next_frame(9).first));
  EXPECT_EQ(scan.frame_id(), "map");
  EXPECT_EQ(scan.pose().position().x(), 2.0);
  EXPECT_NEAR(scan.pose().orientation().z(), std::sin(0.25), 1e-12);
  EXPECT_EQ(scan.start_angle(), -1.0);
  EXPECT_EQ(scan.end_angle(), 1.0);
  ASSERT_EQ(scan.ranges_size(), 5);
  EXPECT_EQ(scan.ranges(0), 1.0);
  EXPECT_EQ(scan.ranges(4), 3.0);
  for (int i : {1, 2, 3}) EXPECT_TRUE(std::isinf(scan.ranges(i))) << "beam " << i;
  // And a camera frame on the camera channel, as Foxglove's Image panel takes it.
  v1::CameraFrame frame;
  frame.set_image_stamp_s(1.7e9 + 0.25);
  frame.set_format("jpeg");
  frame.set_data("\xff\xd8 not really a jpeg");
  f.server.on_camera(*created.session, frame);
  foxglove::CompressedImage image;
  ASSERT_TRUE(image.ParseFromString(c.next_frame(10).first));
  EXPECT_EQ(image.format(), "jpeg");
  EXPECT_EQ(image.data(), frame.data());
  EXPECT_EQ(image.timestamp().seconds(), 1'700'000'000);
  EXPECT_EQ(image.timestamp().nanos(), 250'000'000);

  c.send(
      {{"op", "subscribe"}, {"subscriptions", {{{"id", 8}, {"channelId", ids[base + "force"]}}}}});
  const json in_use = c.next_json("status");
  EXPECT_EQ(in_use["level"], 2);
  EXPECT_NE(in_use["message"].get<std::string>().find("in use"), std::string::npos);

  session::SessionCredentials credentials;
  credentials.session_id = id;
  credentials.token = created.token;
  f.manager.close(credentials);
  const json gone = c.next_json("unadvertise");
  EXPECT_EQ(gone["channelIds"].size(), 7u);
}

TEST(FoxgloveServerTest, AClientThatStopsReadingAndVanishesCostsItsQueueAndNothingElse) {
  Fixture f;
  for (int i = 0; i < 16; ++i) f.session();
  {
    // A small window, every channel subscribed, nothing read: the server's writes back up.
    net::io_context ioc;
    tcp::socket raw(ioc);
    raw.open(tcp::v4());
    raw.set_option(net::socket_base::receive_buffer_size(4096));
    raw.connect(tcp::endpoint(net::ip::make_address("127.0.0.1"),
                              static_cast<unsigned short>(f.server.port())));
    websocket::stream<beast::tcp_stream> ws(std::move(raw));
    ws.set_option(websocket::stream_base::decorator([](websocket::request_type& req) {
      req.set(beast::http::field::sec_websocket_protocol, "foxglove.websocket.v1");
    }));
    ws.handshake("127.0.0.1", "/");
    std::size_t channels = 0;
    for (int i = 0; i < 50 && channels < 113; ++i) {
      beast::flat_buffer b;
      ws.read(b);
      if (!ws.got_text()) continue;
      const json j = json::parse(beast::buffers_to_string(b.data()));
      if (j["op"] != "advertise") continue;
      json subs = json::array();
      for (const json& c : j["channels"])
        subs.push_back({{"id", channels++}, {"channelId", c["id"]}});
      ws.write(net::buffer(json{{"op", "subscribe"}, {"subscriptions", subs}}.dump()));
    }
    ASSERT_EQ(channels, 113u) << "16 sessions' seven channels and /tf";
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    while (f.server.dropped() == 0 && std::chrono::steady_clock::now() < until) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    EXPECT_GT(f.server.dropped(), 0u) << "its queue is bounded: the oldest go";
    // Gone without a word while the server is still writing to it.
    beast::get_lowest_layer(ws).socket().set_option(net::socket_base::linger(true, 0));
    beast::get_lowest_layer(ws).socket().close();
  }
  // The server goes on: the next client is served.
  Client c(f.server.port(), "foxglove.sdk.v1");
  EXPECT_EQ(c.next_json("serverInfo")["name"], "conav-server test");
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (f.server.clients() != 1 && std::chrono::steady_clock::now() < until) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  EXPECT_EQ(f.server.clients(), 1u) << "the vanished client is forgotten";
}

}  // namespace
}  // namespace conav::foxglove_ws
