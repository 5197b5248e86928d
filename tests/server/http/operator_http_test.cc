// The operator page's server on loopback, spoken to with Beast's own client: what the page
// asks for, what a bad client sends, and the live protocol of one session.
#include "server/http/operator_http.h"

#include <chrono>
#include <cstring>
#include <thread>

#include <gtest/gtest.h>
#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <nlohmann/json.hpp>

#include "server/core/planning/plan_tree.h"
#include "server/session/clock.h"

namespace conav::http {
namespace {

namespace beast = boost::beast;
namespace bhttp = beast::http;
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
  session::SessionManager manager{
      params, clock,
      session::ApiKeys::parse(
          "root admin aaaaaaaaaaaaaaaaaaaa\nann operator bbbbbbbbbbbbbbbbbbbb\n", "keys")};
  std::shared_ptr<session::AuthThrottle> throttle = std::make_shared<session::AuthThrottle>();
  std::shared_ptr<LatestCameras> cameras = std::make_shared<LatestCameras>();
  OperatorHttp page{{"127.0.0.1:0", 50.0, 8, {}, throttle, cameras}, manager};
  Fixture() { planning::silence_planner_info_logs(); }

  session::SessionManager::Created session(const std::string& key) {
    session::SessionRequest r;
    r.map_id = "default";
    const geometry::Scenario s = geometry::builtin_scenario("default");
    r.start = s.start;
    r.goal = s.goal;
    r.planner = params.planner;
    r.guidance = params.guidance;
    return manager.create(r, manager.caller(key));
  }
};

bhttp::response<bhttp::string_body> get(int port, const std::string& target,
                                        const std::string& bearer = "") {
  net::io_context ioc;
  beast::tcp_stream stream(ioc);
  stream.connect(
      tcp::endpoint(net::ip::make_address("127.0.0.1"), static_cast<unsigned short>(port)));
  bhttp::request<bhttp::string_body> req{bhttp::verb::get, target, 11};
  req.set(bhttp::field::host, "127.0.0.1");
  if (!bearer.empty()) req.set(bhttp::field::authorization, "Bearer " + bearer);
  bhttp::write(stream, req);
  beast::flat_buffer buffer;
  bhttp::response<bhttp::string_body> res;
  bhttp::read(stream, buffer, res);
  return res;
}

TEST(OperatorHttpTest, ServesThePageAndTheListOnlyWithAnApiKey) {
  Fixture f;
  const auto created = f.session("bbbbbbbbbbbbbbbbbbbb");
  const auto page = get(f.page.port(), "/");
  EXPECT_EQ(page.result(), bhttp::status::ok);
  EXPECT_NE(page.body().find("<svg id=\"scene\""), std::string::npos);
  EXPECT_NE(std::string(page["Content-Security-Policy"]).find("default-src 'none'"),
            std::string::npos);
  EXPECT_EQ(get(f.page.port(), "/app.js").result(), bhttp::status::ok);
  EXPECT_EQ(get(f.page.port(), "/nothing").result(), bhttp::status::not_found);

  const auto none = get(f.page.port(), "/api/sessions");
  EXPECT_EQ(none.result(), bhttp::status::unauthorized);
  EXPECT_NE(json::parse(none.body())["error"].get<std::string>().find("key"), std::string::npos);
  EXPECT_EQ(get(f.page.port(), "/api/sessions", "wrong-key-wrong-key").result(),
            bhttp::status::unauthorized);
  const json list = json::parse(get(f.page.port(), "/api/sessions", "bbbbbbbbbbbbbbbbbbbb").body());
  ASSERT_EQ(list["sessions"].size(), 1u);
  EXPECT_EQ(list["sessions"][0]["session_id"], created.id);
  // Still planning, or done already: the planner's thread decides, not this test.
  const std::string state = list["sessions"][0]["state"];
  EXPECT_TRUE(state == "planning" || state == "ready") << state;
}

TEST(OperatorHttpTest, BadRequestsCostOnlyTheirOwnConnection) {
  Fixture f;
  net::io_context ioc;
  {
    tcp::socket s(ioc);
    s.connect(tcp::endpoint(net::ip::make_address("127.0.0.1"),
                            static_cast<unsigned short>(f.page.port())));
    const std::string junk = "GARBAGE \x01\x02 HTTP/9\r\n\r\n";
    net::write(s, net::buffer(junk));
    beast::error_code ec;
    char buf[64];
    s.read_some(net::buffer(buf), ec);
    EXPECT_TRUE(ec) << "a malformed request gets the connection closed";
  }
  {
    tcp::socket s(ioc);
    s.connect(tcp::endpoint(net::ip::make_address("127.0.0.1"),
                            static_cast<unsigned short>(f.page.port())));
    const std::string huge = "GET / HTTP/1.1\r\nX-Big: " + std::string(20000, 'x') + "\r\n\r\n";
    beast::error_code ec;
    net::write(s, net::buffer(huge), ec);
    char buf[64];
    s.read_some(net::buffer(buf), ec);
    EXPECT_TRUE(ec) << "headers past 8 KB get the connection closed";
  }
  const auto post = [&] {
    beast::tcp_stream stream(ioc);
    stream.connect(tcp::endpoint(net::ip::make_address("127.0.0.1"),
                                 static_cast<unsigned short>(f.page.port())));
    bhttp::request<bhttp::string_body> req{bhttp::verb::post, "/api/sessions", 11};
    req.set(bhttp::field::host, "127.0.0.1");
    req.body() = "{}";
    req.prepare_payload();
    bhttp::write(stream, req);
    beast::flat_buffer buffer;
    bhttp::response<bhttp::string_body> res;
    bhttp::read(stream, buffer, res);
    return res.result();
  };
  EXPECT_EQ(post(), bhttp::status::method_not_allowed);
  EXPECT_EQ(get(f.page.port(), "/").result(), bhttp::status::ok) << "and the server goes on";
}

/// A WebSocket client of /api/live: sends `first`, returns the messages read until `n` or close.
std::vector<json> live(int port, const std::string& first, std::size_t n) {
  net::io_context ioc;
  beast::websocket::stream<beast::tcp_stream> ws(ioc);
  beast::get_lowest_layer(ws).connect(
      tcp::endpoint(net::ip::make_address("127.0.0.1"), static_cast<unsigned short>(port)));
  ws.handshake("127.0.0.1", "/api/live");
  ws.write(net::buffer(first));
  std::vector<json> out;
  beast::error_code ec;
  while (out.size() < n) {
    beast::flat_buffer b;
    ws.read(b, ec);
    if (ec) break;
    out.push_back(json::parse(beast::buffers_to_string(b.data())));
  }
  return out;
}

TEST(OperatorHttpTest, ALiveSessionIsASceneThenFramesAndWrongCredentialsAnErrorAlone) {
  Fixture f;
  const auto created = f.session("bbbbbbbbbbbbbbbbbbbb");
  for (int i = 0; i < 500 && !created.session->has_tree(); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ASSERT_TRUE(created.session->has_tree());
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<json> m = live(
      f.page.port(), json({{"session", created.id}, {"token", created.watch_token}}).dump(), 26);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_EQ(m.size(), 26u);
  EXPECT_EQ(m[0]["type"], "scene");
  std::vector<std::string> layers;
  for (const json& l : m[0]["drawing"]["layers"]) layers.push_back(l["id"]);
  EXPECT_EQ(layers, (std::vector<std::string>{"map", "tree", "path", "trail", "marks"}));
  EXPECT_EQ(m[1]["type"], "frame");
  EXPECT_EQ(m[1]["live"]["id"], "live");
  EXPECT_FALSE(m[1].contains("path")) << "the scene had the path: frames send it on change only";
  bool ready = false;
  for (const json& e : m[1]["events"]) ready = ready || e["kind"] == "ready";
  EXPECT_TRUE(ready) << m[1]["events"].dump();
  EXPECT_TRUE(m[2]["events"].empty()) << "each event once";
  // 25 frames at 50 Hz: about half a second (generous: a loaded machine).
  EXPECT_GT(seconds, 0.3);
  EXPECT_LT(seconds, 5.0);
  for (int i = 0; i < 200 && created.session->info().watchers > 0; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  EXPECT_EQ(created.session->info().watchers, 0u) << "the page's watcher went with its socket";

  for (const std::string& bad :
       {json({{"session", created.id}, {"token", "not-the-token"}}).dump(),
        json({{"session", "s-nope"}, {"token", created.watch_token}}).dump(),
        json({{"session", created.id}, {"api_key", "wrong-key-wrong-key"}}).dump(),
        std::string("not json"), json({{"token", created.watch_token}}).dump()}) {
    const std::vector<json> r = live(f.page.port(), bad, 5);
    ASSERT_EQ(r.size(), 1u) << bad;
    EXPECT_EQ(r[0]["type"], "error") << bad;
    EXPECT_FALSE(r[0]["message"].get<std::string>().empty());
  }
  // An operator's key sees its own session; the admin's too.
  EXPECT_EQ(live(f.page.port(),
                 json({{"session", created.id}, {"api_key", "aaaaaaaaaaaaaaaaaaaa"}}).dump(),
                 1)[0]["type"],
            "scene");
}

// Breaking it looks like: no binary message (the page has no camera), the same frame sent
// again on every tick, or its header not the frame's number and capture time.
TEST(OperatorHttpTest, TheSessionsCameraGoesToThePageEachFrameOnceBesideItsJson) {
  Fixture f;
  const auto created = f.session("bbbbbbbbbbbbbbbbbbbb");
  const std::shared_ptr<LatestCameras>& cameras = f.cameras;
  cameras->put(created.id, "JPEG-BYTES-1", 1234.5);

  net::io_context ioc;
  beast::websocket::stream<beast::tcp_stream> ws(ioc);
  beast::get_lowest_layer(ws).connect(tcp::endpoint(net::ip::make_address("127.0.0.1"),
                                                    static_cast<unsigned short>(f.page.port())));
  ws.handshake("127.0.0.1", "/api/live");
  ws.write(net::buffer(json({{"session", created.id}, {"token", created.watch_token}}).dump()));
  std::vector<std::string> binary;
  int text = 0;
  // 40 messages at 50 Hz: the first frame once, then (put meanwhile) the second once.
  for (int i = 0; i < 40; ++i) {
    beast::flat_buffer b;
    ws.read(b);
    if (ws.got_text()) {
      ++text;
    } else {
      binary.push_back(beast::buffers_to_string(b.data()));
    }
    if (i == 20) cameras->put(created.id, "JPEG-BYTES-2", 1235.5);
  }
  EXPECT_GT(text, 30) << "the page's own messages go on beside the camera";
  ASSERT_EQ(binary.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    ASSERT_EQ(binary[i].size(), 16u + 12u);
    std::uint64_t number = 0;
    double stamp = 0;
    std::memcpy(&number, binary[i].data(), 8);
    std::memcpy(&stamp, binary[i].data() + 8, 8);
    EXPECT_EQ(number, i + 1);
    EXPECT_DOUBLE_EQ(stamp, 1234.5 + static_cast<double>(i));
    EXPECT_EQ(binary[i].substr(16), "JPEG-BYTES-" + std::to_string(i + 1));
  }
}

}  // namespace
}  // namespace conav::http

namespace conav::http {
namespace {

// Breaking it looks like: ten wrong keys each answered in under a millisecond (the page's
// doors outside the throttle, as before issue 26), or the page keeping a throttle of its
// own that the gRPC service's failures never reach.
TEST(OperatorHttpTest, WrongKeysAndWrongWebSocketCredentialsAreAnsweredLate) {
  Fixture f;
  const auto created = f.session("bbbbbbbbbbbbbbbbbbbb");
  const auto timed_get = [&] {
    const auto t0 = std::chrono::steady_clock::now();
    EXPECT_EQ(get(f.page.port(), "/api/sessions", "wrong-key-wrong-key").result(),
              bhttp::status::unauthorized);
    return std::chrono::steady_clock::now() - t0;
  };
  for (int i = 0; i < session::AuthThrottle::kFreeFailures; ++i) timed_get();
  // Lower bounds only: the answer is held back at least this long, however busy the machine.
  EXPECT_GE(timed_get(), session::AuthThrottle::kFirstDelay);
  EXPECT_EQ(get(f.page.port(), "/api/sessions", "bbbbbbbbbbbbbbbbbbbb").result(), bhttp::status::ok)
      << "a valid key is answered, and at once";
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<json> r =
      live(f.page.port(), json({{"session", created.id}, {"token", "not-the-token"}}).dump(), 1);
  EXPECT_GE(std::chrono::steady_clock::now() - t0, 2 * session::AuthThrottle::kFirstDelay)
      << "the WebSocket's wrong token counts with the keys, after a valid key";
  ASSERT_EQ(r.size(), 1u);
  EXPECT_EQ(r[0]["type"], "error");
  EXPECT_GE(f.throttle->failures("127.0.0.1", session::AuthThrottle::Clock::now()), 6.5)
      << "the throttle handed in is the one counting";
}

}  // namespace
}  // namespace conav::http
