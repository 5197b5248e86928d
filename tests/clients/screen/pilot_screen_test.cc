// The pilot's screen on loopback, spoken to with Beast's own client as the page speaks: the
// files, the hello and status, and frames latest wins with one in flight.
#include "clients/screen/pilot_screen.h"

#include <chrono>
#include <cstring>
#include <thread>

#include <gtest/gtest.h>
#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <nlohmann/json.hpp>

#include "clients/screen/screen_feeds.h"

namespace conav::clients {
namespace {

namespace beast = boost::beast;
namespace bhttp = beast::http;
namespace websocket = beast::websocket;
namespace net = boost::asio;
using tcp = net::ip::tcp;
using nlohmann::json;

std::shared_ptr<const ScreenFrame> frame(std::uint64_t number, const std::string& jpeg) {
  auto f = std::make_shared<ScreenFrame>();
  f->number = number;
  f->image_stamp_s = 1000.0 + static_cast<double>(number);
  f->jpeg = jpeg;
  return f;
}

struct Page {
  net::io_context ioc;
  websocket::stream<beast::tcp_stream> ws{ioc};

  Page(int port, const std::string& origin = "") {
    beast::get_lowest_layer(ws).connect(
        tcp::endpoint(net::ip::make_address("127.0.0.1"), static_cast<unsigned short>(port)));
    const std::string host = "127.0.0.1:" + std::to_string(port);
    ws.set_option(websocket::stream_base::decorator([origin](websocket::request_type& req) {
      if (!origin.empty()) req.set(bhttp::field::origin, origin);
    }));
    ws.handshake(host, "/ws");
  }
  /// The next message; binary ones as "BINARY:" + bytes.
  std::string read() {
    beast::flat_buffer b;
    ws.read(b);
    const std::string s = beast::buffers_to_string(b.data());
    return ws.got_text() ? s : "BINARY:" + s;
  }
  /// The next frame, skipping status messages (at most `n` of them).
  std::string next_frame(int n = 100) {
    for (int i = 0; i < n; ++i) {
      const std::string m = read();
      if (m.starts_with("BINARY:")) return m.substr(7);
    }
    return "";
  }
};

struct Fixture {
  LatestFrame frames;
  int status_calls = 0;
  PilotScreen screen{
      {.listen = "127.0.0.1:0", .show_path = true, .status_hz = 50.0}, frames, [this] {
        ++status_calls;
        return std::string(R"({"link":true,"round_trip_ms":3})");
      }};
  Fixture() {
    frames.set_on_new([this] { screen.frame_arrived(); });
  }
  int port() const { return std::stoi(screen.url().substr(screen.url().rfind(':') + 1)); }
};

TEST(PilotScreenTest, ServesItsPageAndSaysItsUrl) {
  Fixture f;
  EXPECT_EQ(f.screen.url().rfind("http://127.0.0.1:", 0), 0u) << f.screen.url();
  net::io_context ioc;
  for (const auto& [target, status] :
       std::vector<std::pair<std::string, bhttp::status>>{{"/", bhttp::status::ok},
                                                          {"/screen.js", bhttp::status::ok},
                                                          {"/nothing", bhttp::status::not_found}}) {
    beast::tcp_stream stream(ioc);
    stream.connect(
        tcp::endpoint(net::ip::make_address("127.0.0.1"), static_cast<unsigned short>(f.port())));
    bhttp::request<bhttp::string_body> req{bhttp::verb::get, target, 11};
    req.set(bhttp::field::host, "127.0.0.1");
    bhttp::write(stream, req);
    beast::flat_buffer buffer;
    bhttp::response<bhttp::string_body> res;
    bhttp::read(stream, buffer, res);
    EXPECT_EQ(res.result(), status) << target;
    if (target == "/") {
      EXPECT_NE(res.body().find("<canvas id=\"view\""), std::string::npos);
      EXPECT_NE(res["Content-Security-Policy"].find("default-src 'none'"), std::string::npos);
    }
  }
}

// Breaking it looks like: a second frame sent before the page said it painted the first (a
// queue in the socket), or frames put meanwhile sent in turn instead of only the newest.
TEST(PilotScreenTest, FramesGoLatestWinsWithOneInFlightUntilThePageSaysItPainted) {
  Fixture f;
  Page page(f.port());
  const json hello = json::parse(page.read());
  EXPECT_EQ(hello["type"], "hello");
  EXPECT_EQ(hello["show_path"], true);
  const json status = json::parse(page.read());
  EXPECT_EQ(status["type"], "status");
  EXPECT_EQ(status["status"]["round_trip_ms"], 3);

  f.frames.put(frame(1, "one"));
  const std::string first = page.next_frame();
  ASSERT_EQ(first.size(), 16u + 3u);
  std::uint64_t number = 0;
  double stamp = 0;
  std::memcpy(&number, first.data(), 8);
  std::memcpy(&stamp, first.data() + 8, 8);
  EXPECT_EQ(number, 1u);
  EXPECT_DOUBLE_EQ(stamp, 1001.0);
  EXPECT_EQ(first.substr(16), "one");

  // Not painted yet: frames 2 and 3 come, and only status messages go for a while.
  f.frames.put(frame(2, "two"));
  f.frames.put(frame(3, "three"));
  for (int i = 0; i < 10; ++i) {
    const std::string m = page.read();
    ASSERT_FALSE(m.starts_with("BINARY:")) << "nothing more in flight before the page paints";
    EXPECT_EQ(json::parse(m)["type"], "status");
  }
  page.ws.write(net::buffer(std::string(R"({"painted": 1})")));
  EXPECT_EQ(page.next_frame().substr(16), "three") << "the newest, never the one in between";
  // Painted, and nothing newer: nothing more is sent.
  page.ws.write(net::buffer(std::string(R"({"painted": 3})")));
  for (int i = 0; i < 10; ++i) ASSERT_FALSE(page.read().starts_with("BINARY:"));
  f.frames.put(frame(4, "four"));
  EXPECT_EQ(page.next_frame().substr(16), "four") << "a new frame goes at once";
}

TEST(PilotScreenTest, APageFromAnotherOriginIsRefused) {
  Fixture f;
  EXPECT_THROW(Page(f.port(), "http://elsewhere.example"), boost::system::system_error);
  Page own(f.port(), f.screen.url().substr(0, f.screen.url().size() - 1));  // Its own origin.
  EXPECT_EQ(json::parse(own.read())["type"], "hello");
}

TEST(PilotScreenTest, ListensOnLoopbackOnlyUnlessInsecure) {
  LatestFrame frames;
  const auto status = [] { return std::string("{}"); };
  for (const auto& [bad, says] :
       std::vector<std::pair<std::string, std::string>>{{"0.0.0.0:0", "--screen-insecure"},
                                                        {"127.0.0.1", "HOST:PORT"},
                                                        {"127.0.0.1:99999", "bad port"},
                                                        {":80", "HOST:PORT"}}) {
    try {
      PilotScreen s({.listen = bad}, frames, status);
      ADD_FAILURE() << bad << " was accepted";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("--screen-listen"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(says), std::string::npos) << e.what();
    }
  }
  PilotScreen open({.listen = "0.0.0.0:0", .insecure = true}, frames, status);
  EXPECT_EQ(open.url().rfind("http://0.0.0.0:", 0), 0u);
  PilotScreen named({.listen = "localhost:0"}, frames, status);
  EXPECT_TRUE(named.url().starts_with("http://127.0.0.1:") ||
              named.url().starts_with("http://[::1]:"))
      << named.url();
}

// Breaking it looks like: a page that names another host (a site that re-pointed its own
// name at 127.0.0.1) getting the page or the camera.
TEST(PilotScreenTest, OnLoopbackItAnswersToLoopbackNamesOnly) {
  Fixture f;
  net::io_context ioc;
  const auto get_with_host = [&](const std::string& host) {
    beast::tcp_stream stream(ioc);
    stream.connect(
        tcp::endpoint(net::ip::make_address("127.0.0.1"), static_cast<unsigned short>(f.port())));
    bhttp::request<bhttp::string_body> req{bhttp::verb::get, "/", 11};
    req.set(bhttp::field::host, host);
    bhttp::write(stream, req);
    beast::flat_buffer buffer;
    bhttp::response<bhttp::string_body> res;
    bhttp::read(stream, buffer, res);
    return res.result();
  };
  const std::string port = std::to_string(f.port());
  EXPECT_EQ(get_with_host("rebound.example:" + port), bhttp::status::forbidden);
  EXPECT_EQ(get_with_host("10.0.0.1:" + port), bhttp::status::forbidden);
  EXPECT_EQ(get_with_host("127.0.0.1:" + port), bhttp::status::ok);
  EXPECT_EQ(get_with_host("localhost:" + port), bhttp::status::ok);
  EXPECT_EQ(get_with_host("[::1]:" + port), bhttp::status::ok);
  // The WebSocket too, with an Origin that matches its (rebound) Host.
  websocket::stream<beast::tcp_stream> ws(ioc);
  beast::get_lowest_layer(ws).connect(
      tcp::endpoint(net::ip::make_address("127.0.0.1"), static_cast<unsigned short>(f.port())));
  ws.set_option(websocket::stream_base::decorator([&](websocket::request_type& req) {
    req.set(bhttp::field::origin, "http://rebound.example:" + port);
  }));
  EXPECT_THROW(ws.handshake("rebound.example:" + port, "/ws"), boost::system::system_error);
}

// Breaking it looks like: a word about a frame that is not the one in flight (a late answer
// from a page's earlier connection) opening the way for the next, or closing it for good.
TEST(PilotScreenTest, OnlyTheWordAboutTheFrameInFlightLetsTheNextGo) {
  Fixture f;
  Page page(f.port());
  page.ws.write(net::buffer(std::string(R"({"painted": 7})")));  // Before any frame: ignored.
  f.frames.put(frame(1, "one"));
  EXPECT_EQ(page.next_frame().substr(16), "one") << "a stray word stops nothing";
  f.frames.put(frame(2, "two"));
  page.ws.write(net::buffer(std::string(R"({"painted": 99})")));
  page.ws.write(net::buffer(std::string("not json")));
  for (int i = 0; i < 10; ++i) {
    ASSERT_FALSE(page.read().starts_with("BINARY:")) << "frame 1 is still in flight";
  }
  page.ws.write(net::buffer(std::string(R"({"painted": 1})")));
  EXPECT_EQ(page.next_frame().substr(16), "two");
}

TEST(WatchedPathTest, ThePathAheadInTheRobotsFrameFromTheNearestPointWithinRange) {
  WatchedPath path;
  EXPECT_TRUE(path.ahead(5.0).empty()) << "no path yet";
  path.set_path({{0, 0}, {1, 0}, {2, 0}, {3, 0}, {9, 0}});
  // The robot at (1, 1) facing -y (toward the path): (2, 0) is 1 m ahead and 1 m to its left.
  path.set_robot({1.0, 1.0, -M_PI / 2});
  const auto a = path.ahead(3.0);
  ASSERT_EQ(a.size(), 3u) << "from (1, 0), the nearest, to (3, 0); (9, 0) is out of range";
  EXPECT_NEAR(a[0][0], 1.0, 1e-12);
  EXPECT_NEAR(a[0][1], 0.0, 1e-12);
  EXPECT_NEAR(a[1][0], 1.0, 1e-12);
  EXPECT_NEAR(a[1][1], 1.0, 1e-12);
}

}  // namespace
}  // namespace conav::clients
