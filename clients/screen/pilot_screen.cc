#include "clients/screen/pilot_screen.h"

#include <chrono>
#include <cstring>
#include <optional>
#include <stdexcept>
#include <thread>
#include <vector>

#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <nlohmann/json.hpp>

#include "clients/screen/page_assets.h"

namespace conav::clients {

namespace beast = boost::beast;
namespace bhttp = beast::http;
namespace websocket = beast::websocket;
namespace net = boost::asio;
using tcp = net::ip::tcp;
using nlohmann::json;

class ScreenSocket;

struct PilotScreen::Impl {
  Options options;
  LatestFrame& frames;
  Status status;
  // Before the io_context: the handlers it destroys at the end still count connections down.
  std::size_t connections = 0;  ///< The io thread's only, as is `pages`.
  std::vector<std::weak_ptr<ScreenSocket>> pages;
  net::io_context ioc{1};
  tcp::acceptor acceptor{ioc};
  net::steady_timer retry{ioc};  ///< An accept that failed is tried again after a pause.
  std::string url;
  std::thread thread;

  Impl(Options o, LatestFrame& f, Status s)
      : options(std::move(o)), frames(f), status(std::move(s)) {}
  void accept();
};

namespace {

/// "HOST:PORT" (IPv6 in brackets, or a name such as localhost) -> the endpoint to bind.
tcp::endpoint screen_endpoint(net::io_context& ioc, const std::string& listen, bool insecure) {
  const auto colon = listen.rfind(':');
  if (colon == std::string::npos || colon == 0) {
    throw std::runtime_error("--screen-listen must be HOST:PORT, not '" + listen + "'");
  }
  std::string host = listen.substr(0, colon);
  if (host.size() > 2 && host.front() == '[' && host.back() == ']') {
    host = host.substr(1, host.size() - 2);
  }
  const std::string port = listen.substr(colon + 1);
  // The resolver would take 99999 and wrap it: the port is checked here.
  if (port.empty() || port.size() > 5 ||
      port.find_first_not_of("0123456789") != std::string::npos || std::stoi(port) > 65535) {
    throw std::runtime_error("--screen-listen: bad port in '" + listen + "' (0 to 65535)");
  }
  tcp::resolver resolver(ioc);
  beast::error_code ec;
  const auto found = resolver.resolve(host, port, tcp::resolver::numeric_service, ec);
  if (ec || found.empty()) {
    throw std::runtime_error("--screen-listen: cannot use '" + listen + "': " + ec.message());
  }
  const tcp::endpoint at = *found.begin();
  if (!insecure && !at.address().is_loopback()) {
    throw std::runtime_error("--screen-listen: " + host +
                             " is not a loopback address; the screen shows the robot's camera "
                             "to anyone who reaches it: add --screen-insecure to serve it there");
  }
  return at;
}

/// Counts a connection while it lives (the io thread's counter).
class Counted {
 public:
  explicit Counted(PilotScreen::Impl& impl) : impl_(impl) { ++impl_.connections; }
  ~Counted() { --impl_.connections; }
  Counted(const Counted&) = delete;
  Counted& operator=(const Counted&) = delete;

 private:
  PilotScreen::Impl& impl_;
};

using Request = bhttp::request<bhttp::string_body>;
using Response = bhttp::response<bhttp::string_body>;

Response response(const Request& req, bhttp::status status, const char* content_type,
                  std::string body) {
  Response res{status, req.version()};
  res.set(bhttp::field::server, "conav-station");
  res.set(bhttp::field::content_type, content_type);
  res.set(bhttp::field::cache_control, "no-store");
  res.set("X-Content-Type-Options", "nosniff");
  res.set("Referrer-Policy", "no-referrer");
  res.set("Content-Security-Policy",
          "default-src 'none'; script-src 'self'; style-src 'self'; connect-src 'self'; "
          "frame-ancestors 'none'; base-uri 'none'; form-action 'none'");
  res.keep_alive(req.keep_alive());
  res.body() = std::move(body);
  res.prepare_payload();
  return res;
}

const char* content_type(const std::string& path) {
  if (path.ends_with(".html")) return "text/html; charset=utf-8";
  if (path.ends_with(".js")) return "text/javascript; charset=utf-8";
  if (path.ends_with(".css")) return "text/css; charset=utf-8";
  return "application/octet-stream";
}

std::string field(const Request& req, bhttp::field f) {
  const auto it = req.find(f);
  return it == req.end() ? std::string() : std::string(it->value().data(), it->value().size());
}

/// A page from elsewhere (another site open in the pilot's browser) must not read the camera:
/// a WebSocket's Origin, when the browser sends one, must be this page's own.
bool same_origin(const Request& req) {
  const std::string origin = field(req, bhttp::field::origin);
  const std::string host = field(req, bhttp::field::host);
  return origin.empty() || origin == "http://" + host || origin == "https://" + host;
}

/// On loopback, the page answers to loopback names only: a site that re-points its own name at
/// 127.0.0.1 (DNS rebinding) would otherwise pass the Origin check with its own Host.
bool loopback_host(const Request& req) {
  std::string host = field(req, bhttp::field::host);
  if (host.starts_with('[')) {
    host = host.substr(1, host.find(']') == std::string::npos ? 0 : host.find(']') - 1);
  } else {
    host = host.substr(0, host.find(':'));
  }
  if (host == "localhost") return true;
  beast::error_code ec;
  const auto address = net::ip::make_address(host, ec);
  return !ec && address.is_loopback();
}

}  // namespace

/// One page's feed: the status every 1/status_hz, and the newest frame whenever the page has
/// painted the one before. One write at a time; a status due while a frame is written waits
/// for it, and frames that come meanwhile are replaced by newer ones (LatestFrame).
class ScreenSocket : public std::enable_shared_from_this<ScreenSocket> {
 public:
  ScreenSocket(tcp::socket socket, PilotScreen::Impl& impl)
      : ws_(std::move(socket)), impl_(impl), counted_(impl), timer_(ws_.get_executor()) {}

  void run(Request req) {
    ws_.set_option(websocket::stream_base::timeout::suggested(beast::role_type::server));
    ws_.read_message_max(1024);
    ws_.async_accept(req, [self = shared_from_this()](beast::error_code ec) {
      if (ec) return;
      self->impl_.pages.push_back(self);
      self->out_ = json{{"type", "hello"}, {"show_path", self->impl_.options.show_path}}.dump();
      self->write_text();
      self->read();
      self->tick();
    });
  }

  /// Sends what is due, if nothing is being written.
  void pump() {
    if (writing_ || closed_) return;
    if (status_due_) {
      status_due_ = false;
      out_ = R"({"type":"status","status":)" + impl_.status() + "}";
      write_text();
      return;
    }
    const std::shared_ptr<const ScreenFrame> f = impl_.frames.get();
    if (!f || f->number == sent_ || painted_ != sent_) return;
    sent_ = f->number;
    frame_ = f;
    // 16 bytes before the JPEG: the frame's number and its capture time, little-endian.
    std::memcpy(header_, &f->number, 8);
    std::memcpy(header_ + 8, &f->image_stamp_s, 8);
    const std::array<net::const_buffer, 2> message{net::buffer(header_, sizeof header_),
                                                   net::buffer(f->jpeg)};
    writing_ = true;
    ws_.binary(true);
    ws_.async_write(message, [self = shared_from_this()](beast::error_code ec, std::size_t) {
      self->written(ec);
    });
  }

 private:
  void write_text() {
    writing_ = true;
    ws_.text(true);
    ws_.async_write(
        net::buffer(out_),
        [self = shared_from_this()](beast::error_code ec, std::size_t) { self->written(ec); });
  }

  void written(beast::error_code ec) {
    writing_ = false;
    frame_.reset();
    if (ec) {
      close();
      return;
    }
    pump();
  }

  void read() {
    ws_.async_read(in_, [self = shared_from_this()](beast::error_code ec, std::size_t) {
      if (ec) {
        self->close();
        return;
      }
      // {"painted": N}: the page drew frame N and can take the next. Anything else is ignored.
      const json j = json::parse(beast::buffers_to_string(self->in_.data()), nullptr, false);
      self->in_.consume(self->in_.size());
      // Only for the frame in flight: a late word about a frame of an earlier connection
      // must not stand for this one's.
      if (j.is_object() && j.contains("painted") && j["painted"].is_number_unsigned() &&
          j["painted"].get<std::uint64_t>() == self->sent_) {
        self->painted_ = self->sent_;
        self->pump();
      }
      self->read();
    });
  }

  void tick() {
    timer_.expires_after(std::chrono::duration_cast<std::chrono::steady_clock::duration>(
        std::chrono::duration<double>(1.0 / impl_.options.status_hz)));
    timer_.async_wait([self = shared_from_this()](beast::error_code ec) {
      if (ec || self->closed_) return;
      self->status_due_ = true;
      self->pump();
      self->tick();
    });
  }

  void close() {
    closed_ = true;
    timer_.cancel();
  }

  websocket::stream<beast::tcp_stream> ws_;
  PilotScreen::Impl& impl_;
  Counted counted_;
  net::steady_timer timer_;
  beast::flat_buffer in_;
  std::string out_;
  std::shared_ptr<const ScreenFrame> frame_;  ///< Kept alive while it is written.
  char header_[16] = {};
  std::uint64_t sent_ = 0, painted_ = 0;
  bool writing_ = false, status_due_ = true, closed_ = false;
};

namespace {

/// One HTTP connection: the page's files answered in turn, or a ScreenSocket on an upgrade.
class HttpConnection : public std::enable_shared_from_this<HttpConnection> {
 public:
  HttpConnection(tcp::socket socket, PilotScreen::Impl& impl)
      : stream_(std::move(socket)), impl_(impl), counted_(impl) {}

  void read() {
    parser_.emplace();
    parser_->body_limit(8 * 1024);
    parser_->header_limit(8 * 1024);
    stream_.expires_after(std::chrono::seconds(30));
    bhttp::async_read(stream_, buffer_, *parser_,
                      [self = shared_from_this()](beast::error_code ec, std::size_t) {
                        if (!ec) self->on_read();
                      });
  }

 private:
  void on_read() {
    Request req = parser_->release();
    std::string path(req.target().data(), req.target().size());
    path = path.substr(0, path.find('?'));
    if (!impl_.options.insecure && !loopback_host(req)) {
      write(response(req, bhttp::status::forbidden, "text/plain",
                     "this screen answers to loopback addresses only\n"));
      return;
    }
    if (websocket::is_upgrade(req)) {
      if (path != "/ws") {
        write(response(req, bhttp::status::not_found, "text/plain", "WebSocket at /ws only\n"));
      } else if (!same_origin(req)) {
        write(response(req, bhttp::status::forbidden, "text/plain",
                       "this screen serves its own page only\n"));
      } else {
        stream_.expires_never();
        std::make_shared<ScreenSocket>(stream_.release_socket(), impl_)->run(std::move(req));
      }
      return;
    }
    if (req.method() != bhttp::verb::get) {
      Response r = response(req, bhttp::status::method_not_allowed, "text/plain", "GET only\n");
      r.set(bhttp::field::allow, "GET");
      write(std::move(r));
      return;
    }
    if (path == "/") path = "/screen.html";
    if (const auto& assets = screen::page_assets(); assets.contains(path)) {
      write(response(req, bhttp::status::ok, content_type(path), std::string(assets.at(path))));
    } else if (path == "/healthz") {
      write(response(req, bhttp::status::ok, "text/plain", "ok\n"));
    } else {
      write(response(req, bhttp::status::not_found, "text/plain", "no such page\n"));
    }
  }

  void write(Response res) {
    auto r = std::make_shared<Response>(std::move(res));
    bhttp::async_write(stream_, *r,
                       [self = shared_from_this(), r](beast::error_code ec, std::size_t) {
                         if (ec) return;
                         if (r->need_eof()) {
                           beast::error_code ignored;
                           self->stream_.socket().shutdown(tcp::socket::shutdown_send, ignored);
                           return;
                         }
                         self->read();
                       });
  }

  beast::tcp_stream stream_;
  PilotScreen::Impl& impl_;
  Counted counted_;
  beast::flat_buffer buffer_;
  std::optional<bhttp::request_parser<bhttp::string_body>> parser_;
};

}  // namespace

void PilotScreen::Impl::accept() {
  acceptor.async_accept([this](beast::error_code ec, tcp::socket socket) {
    if (ec == net::error::operation_aborted) return;
    if (ec) {
      // Out of descriptors, say: a pause, not a loop that spins a core.
      retry.expires_after(std::chrono::milliseconds(100));
      retry.async_wait([this](beast::error_code e) {
        if (!e) accept();
      });
      return;
    }
    if (connections >= options.max_connections) {
      beast::error_code ignored;
      socket.close(ignored);
    } else {
      // Without it a frame's last segment can wait for the peer's delayed ACK (40 ms on
      // Linux): Nagle's algorithm holds a small segment while one is unacknowledged.
      beast::error_code ignored;
      socket.set_option(tcp::no_delay(true), ignored);
      std::make_shared<HttpConnection>(std::move(socket), *this)->read();
    }
    accept();
  });
}

PilotScreen::PilotScreen(Options options, LatestFrame& frames, Status status)
    : impl_(std::make_unique<Impl>(std::move(options), frames, std::move(status))) {
  if (!(impl_->options.status_hz > 0.0 && impl_->options.status_hz <= 50.0)) {
    throw std::runtime_error("the screen's status rate must be in (0, 50] Hz");
  }
  const tcp::endpoint at =
      screen_endpoint(impl_->ioc, impl_->options.listen, impl_->options.insecure);
  beast::error_code ec;
  impl_->acceptor.open(at.protocol(), ec);
  if (!ec) impl_->acceptor.set_option(net::socket_base::reuse_address(true), ec);
  if (!ec) impl_->acceptor.bind(at, ec);
  if (!ec) impl_->acceptor.listen(net::socket_base::max_listen_connections, ec);
  if (ec) {
    throw std::runtime_error("--screen-listen: cannot listen on " + impl_->options.listen + ": " +
                             ec.message());
  }
  const auto address = impl_->acceptor.local_endpoint().address();
  impl_->url = "http://" +
               (address.is_v6() ? "[" + address.to_string() + "]" : address.to_string()) + ":" +
               std::to_string(impl_->acceptor.local_endpoint().port()) + "/";
  impl_->accept();
  impl_->thread = std::thread([this] { impl_->ioc.run(); });
}

PilotScreen::~PilotScreen() {
  impl_->ioc.stop();
  impl_->thread.join();
}

void PilotScreen::frame_arrived() {
  net::post(impl_->ioc, [impl = impl_.get()] {
    std::erase_if(impl->pages, [](const std::weak_ptr<ScreenSocket>& p) { return p.expired(); });
    for (const auto& p : impl->pages) {
      if (const auto page = p.lock()) page->pump();
    }
  });
}

std::string PilotScreen::url() const { return impl_->url; }

}  // namespace conav::clients
