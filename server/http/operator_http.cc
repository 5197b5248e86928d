#include "server/http/operator_http.h"

#include <array>
#include <chrono>
#include <cstring>
#include <optional>
#include <stdexcept>

#include <spdlog/spdlog.h>
#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>

#include "server/http/listen_endpoint.h"
#include "server/http/live_feed.h"
#include "server/http/page_assets.h"
#include "server/session/service_error.h"

namespace conav::http {

namespace beast = boost::beast;
namespace bhttp = beast::http;
namespace websocket = beast::websocket;
namespace net = boost::asio;
using tcp = net::ip::tcp;
using nlohmann::json;

struct OperatorHttp::Impl {
  Options options;
  session::SessionManager& manager;
  // Before the io_context: the handlers it destroys at the end still count connections down.
  std::size_t connections = 0;  ///< The io thread's only.
  net::io_context ioc{1};
  tcp::acceptor acceptor{ioc};
  net::steady_timer retry{ioc};  ///< An accept that failed is tried again after a pause.
  std::thread thread;

  std::shared_ptr<session::AuthThrottle> throttle;

  Impl(Options o, session::SessionManager& m)
      : options(std::move(o)),
        manager(m),
        throttle(options.throttle ? options.throttle : std::make_shared<session::AuthThrottle>()) {}
  void accept();
  /// A failed credential from `peer`: how long to hold its answer back.
  std::chrono::milliseconds on_auth_failure(const tcp::socket& peer,
                                            const std::string& forwarded_for) {
    beast::error_code ec;
    const tcp::endpoint from = peer.remote_endpoint(ec);
    const std::string host = ec ? std::string() : from.address().to_string();
    return throttle->on_failure(session::client_of(host, forwarded_for, options.trusted_proxies),
                                session::AuthThrottle::Clock::now());
  }
};

namespace {

/// Counts a connection while it lives (the io thread's counter).
class Counted {
 public:
  explicit Counted(OperatorHttp::Impl& impl) : impl_(impl) { ++impl_.connections; }
  ~Counted() { --impl_.connections; }
  Counted(const Counted&) = delete;
  Counted& operator=(const Counted&) = delete;

 private:
  OperatorHttp::Impl& impl_;
};

using Request = bhttp::request<bhttp::string_body>;
using Response = bhttp::response<bhttp::string_body>;

Response response(const Request& req, bhttp::status status, std::string content_type,
                  std::string body) {
  Response res{status, req.version()};
  res.set(bhttp::field::server, "conav");
  res.set(bhttp::field::content_type, content_type);
  res.set(bhttp::field::cache_control, "no-store");
  res.set("X-Content-Type-Options", "nosniff");
  res.set("Referrer-Policy", "no-referrer");
  // Everything the page uses is its own: nothing may load from elsewhere.
  res.set("Content-Security-Policy",
          "default-src 'none'; script-src 'self'; style-src 'self'; img-src 'self' data:; "
          "connect-src 'self'; frame-ancestors 'none'; base-uri 'none'; form-action 'none'");
  res.keep_alive(req.keep_alive());
  res.body() = std::move(body);
  res.prepare_payload();
  return res;
}

Response error_json(const Request& req, bhttp::status status, const std::string& message) {
  return response(req, status, "application/json", json({{"error", message}}).dump());
}

bhttp::status http_status(session::ErrorCode code) {
  switch (code) {
    case session::ErrorCode::kUnauthenticated:
      return bhttp::status::unauthorized;
    case session::ErrorCode::kPermissionDenied:
      return bhttp::status::forbidden;
    case session::ErrorCode::kNotFound:
      return bhttp::status::not_found;
    case session::ErrorCode::kInvalidArgument:
      return bhttp::status::bad_request;
    default:
      return bhttp::status::service_unavailable;
  }
}

bool is_auth_failure(session::ErrorCode code) {
  return code == session::ErrorCode::kUnauthenticated ||
         code == session::ErrorCode::kPermissionDenied;
}

std::string header(const Request& req, std::string_view name) {
  const auto it = req.find(boost::string_view(name.data(), name.size()));
  return it == req.end() ? std::string() : std::string(it->value().data(), it->value().size());
}

std::string content_type(const std::string& path) {
  if (path.ends_with(".html")) return "text/html; charset=utf-8";
  if (path.ends_with(".js")) return "text/javascript; charset=utf-8";
  if (path.ends_with(".css")) return "text/css; charset=utf-8";
  return "application/octet-stream";
}

/// "Bearer KEY" -> KEY; "" when absent.
std::string bearer(const Request& req) {
  const auto it = req.find(bhttp::field::authorization);
  if (it == req.end()) return "";
  const std::string_view v(it->value().data(), it->value().size());
  constexpr std::string_view kPrefix = "Bearer ";
  return v.starts_with(kPrefix) ? std::string(v.substr(kPrefix.size())) : std::string();
}

Response handle(OperatorHttp::Impl& impl, const Request& req) {
  if (req.method() != bhttp::verb::get) {
    Response r = error_json(req, bhttp::status::method_not_allowed, "only GET is served here");
    r.set(bhttp::field::allow, "GET");
    return r;
  }
  std::string path(req.target().data(), req.target().size());
  path = path.substr(0, path.find('?'));
  if (path == "/") path = "/index.html";
  if (const auto& assets = page_assets(); assets.contains(path)) {
    return response(req, bhttp::status::ok, content_type(path), std::string(assets.at(path)));
  }
  if (path == "/api/sessions") {
    try {
      const session::Caller caller = impl.manager.caller(bearer(req));
      return response(req, bhttp::status::ok, "application/json",
                      session_list(impl.manager, caller).dump());
    } catch (const session::ServiceError& e) {
      return error_json(req, http_status(e.code()), e.what());
    }
  }
  if (path == "/healthz") return response(req, bhttp::status::ok, "text/plain", "ok\n");
  return error_json(req, bhttp::status::not_found, "no such page: " + path);
}

/// One session's live view over a WebSocket: credentials first, then a scene and frames at
/// the server's rate. Frames that come due while a message is still being written make one
/// frame, built from the newest state when that write ends: a slow page gets fewer frames,
/// never a queue. Camera frames go only when no live frame is due.
class LiveSocket : public std::enable_shared_from_this<LiveSocket> {
 public:
  LiveSocket(tcp::socket socket, OperatorHttp::Impl& impl)
      : ws_(std::move(socket)), impl_(impl), counted_(impl), timer_(ws_.get_executor()) {}
  ~LiveSocket() {
    if (session_) session_->remove_watcher();
  }

  void run(Request req) {
    forwarded_for_ = header(req, "X-Forwarded-For");
    ws_.set_option(websocket::stream_base::timeout::suggested(beast::role_type::server));
    ws_.read_message_max(4096);
    ws_.async_accept(req, [self = shared_from_this()](beast::error_code ec) {
      if (!ec) self->read_credentials();
    });
  }

 private:
  void read_credentials() {
    timer_.expires_after(std::chrono::seconds(10));
    timer_.async_wait([self = shared_from_this()](beast::error_code ec) {
      if (!ec && !self->feed_) self->fail("no credentials within 10 s");
    });
    ws_.async_read(in_, [self = shared_from_this()](beast::error_code ec, std::size_t) {
      if (!ec) self->on_credentials();
    });
  }

  void on_credentials() {
    timer_.cancel();
    session::SessionCredentials c;
    try {
      const json j = json::parse(beast::buffers_to_string(in_.data()));
      c.session_id = j.at("session").get<std::string>();
      c.token = j.value("token", "");
      c.api_key = j.value("api_key", "");
    } catch (const json::exception&) {
      fail(
          R"(the first message must be {"session": ID, "token": WATCH_TOKEN} or {"session": ID, "api_key": KEY})");
      return;
    }
    in_.consume(in_.size());
    std::shared_ptr<session::Session> s;
    try {
      s = impl_.manager.authorize(c, session::Need::kWatch);
    } catch (const session::ServiceError& e) {
      const auto delay = is_auth_failure(e.code())
                             ? impl_.on_auth_failure(ws_.next_layer().socket(), forwarded_for_)
                             : std::chrono::milliseconds(0);
      if (delay.count() == 0) {
        fail(e.what());
        return;
      }
      timer_.expires_after(delay);
      timer_.async_wait(
          [self = shared_from_this(), why = std::string(e.what())](beast::error_code ec) {
            if (!ec) self->fail(why);
          });
      return;
    }
    if (!s->add_watcher(impl_.manager.params().max_watchers_per_session)) {
      fail("session '" + s->id() + "' has its limit of watchers");
      return;
    }
    session_ = s;
    feed_ = std::make_unique<LiveFeed>(std::move(s));
    send(feed_->scene());
    read_until_closed();
    next_frame_ = std::chrono::steady_clock::now();
    schedule();
  }

  void read_until_closed() {
    ws_.async_read(in_, [self = shared_from_this()](beast::error_code ec, std::size_t) {
      if (ec) {
        self->closed_ = true;
        self->timer_.cancel();
        return;
      }
      self->in_.consume(self->in_.size());  // The page says nothing after its credentials.
      self->read_until_closed();
    });
  }

  void schedule() {
    next_frame_ += std::chrono::duration_cast<std::chrono::steady_clock::duration>(
        std::chrono::duration<double>(1.0 / impl_.options.frame_hz));
    next_frame_ = std::max(next_frame_, std::chrono::steady_clock::now());
    timer_.expires_at(next_frame_);
    timer_.async_wait([self = shared_from_this()](beast::error_code ec) {
      if (ec || self->closed_) return;
      if (self->feed_->session().closed()) {
        self->finish(json{{"type", "end"}, {"reason", "the session was closed"}});
        return;
      }
      // Due while a message is written: it goes when that write ends, before any camera
      // frame, so the camera never takes the map's turn.
      if (self->writing_) {
        self->frame_due_ = true;
      } else {
        self->send(self->feed_->next());
      }
      self->schedule();
    });
  }

  void send(const json& message) {
    out_ = message.dump(-1, ' ', false, json::error_handler_t::replace);
    writing_ = true;
    ws_.text(true);
    ws_.async_write(
        net::buffer(out_),
        [self = shared_from_this()](beast::error_code ec, std::size_t) { self->written(ec); });
  }

  /// The session's newest camera frame, if this page has not had it: written only when
  /// nothing else is, so a slow page gets fewer frames, never a queue.
  void send_camera() {
    if (!impl_.options.cameras || !session_) return;
    std::optional<LatestCameras::Frame> f = impl_.options.cameras->latest(session_->id());
    if (!f || f->number == camera_sent_) return;
    camera_sent_ = f->number;
    camera_ = std::move(f->jpeg);
    std::memcpy(camera_header_, &f->number, 8);
    std::memcpy(camera_header_ + 8, &f->image_stamp_s, 8);
    const std::array<net::const_buffer, 2> message{
        net::buffer(camera_header_, sizeof camera_header_), net::buffer(*camera_)};
    writing_ = true;
    ws_.binary(true);
    ws_.async_write(message, [self = shared_from_this()](beast::error_code ec, std::size_t) {
      self->written(ec);
    });
  }

  void written(beast::error_code ec) {
    writing_ = false;
    camera_.reset();
    if (ec) {
      closed_ = true;
      timer_.cancel();
      return;
    }
    if (closing_ && last_) {
      // The error or end message, held back by a frame being written.
      const json last = std::move(*last_);
      last_.reset();
      send(last);
      return;
    }
    if (closing_) {
      ws_.async_close(websocket::close_code::normal,
                      [self = shared_from_this()](beast::error_code) { self->closed_ = true; });
      return;
    }
    if (frame_due_) {
      frame_due_ = false;
      send(feed_->next());
      return;
    }
    send_camera();
  }

  /// An error message instead of data, then the socket closed.
  void fail(const std::string& why) { finish(json{{"type", "error"}, {"message", why}}); }
  void finish(const json& last) {
    closing_ = true;
    timer_.cancel();
    if (writing_) {
      last_ = last;
    } else {
      send(last);
    }
  }

  websocket::stream<beast::tcp_stream> ws_;
  OperatorHttp::Impl& impl_;
  Counted counted_;
  net::steady_timer timer_;
  beast::flat_buffer in_;
  std::unique_ptr<LiveFeed> feed_;
  std::shared_ptr<session::Session> session_;  ///< Set once it counts as a watcher.
  std::string out_, forwarded_for_;
  bool writing_ = false, closing_ = false, closed_ = false;
  bool frame_due_ = false;    ///< A live frame came due while something else was written.
  std::optional<json> last_;  ///< The message to end with, once the frame in flight is out.
  std::shared_ptr<const std::string> camera_;  ///< The camera frame being written.
  char camera_header_[16] = {};
  std::uint64_t camera_sent_ = 0;
  std::chrono::steady_clock::time_point next_frame_;
};

/// One HTTP connection: requests answered in turn, or handed to a LiveSocket on an upgrade.
class HttpConnection : public std::enable_shared_from_this<HttpConnection> {
 public:
  HttpConnection(tcp::socket socket, OperatorHttp::Impl& impl)
      : stream_(std::move(socket)), impl_(impl), counted_(impl) {}

  void read() {
    parser_.emplace();
    parser_->body_limit(8 * 1024);
    parser_->header_limit(8 * 1024);
    stream_.expires_after(std::chrono::seconds(30));
    bhttp::async_read(
        stream_, buffer_, *parser_,
        [self = shared_from_this()](beast::error_code ec, std::size_t) { self->on_read(ec); });
  }

 private:
  void on_read(beast::error_code ec) {
    if (ec) return;  // Closed, timed out or malformed: the connection ends.
    Request req = parser_->release();
    const std::string target(req.target().data(), req.target().size());
    if (websocket::is_upgrade(req)) {
      if (target == "/api/live") {
        stream_.expires_never();
        std::make_shared<LiveSocket>(stream_.release_socket(), impl_)->run(std::move(req));
        return;
      }
      write(error_json(req, bhttp::status::not_found, "WebSockets are served at /api/live only"));
      return;
    }
    answer(handle(impl_, req), header(req, "X-Forwarded-For"));
  }

  /// A 401 or 403 from a client that keeps failing is written late (the throttle).
  void answer(Response res, const std::string& forwarded_for) {
    const bool failed =
        res.result() == bhttp::status::unauthorized || res.result() == bhttp::status::forbidden;
    const auto delay = failed ? impl_.on_auth_failure(stream_.socket(), forwarded_for)
                              : std::chrono::milliseconds(0);
    if (delay.count() == 0) {
      write(std::move(res));
      return;
    }
    auto r = std::make_shared<Response>(std::move(res));
    held_.expires_after(delay);
    held_.async_wait([self = shared_from_this(), r](beast::error_code ec) {
      if (!ec) self->write(std::move(*r));
    });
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
  OperatorHttp::Impl& impl_;
  Counted counted_;
  net::steady_timer held_{stream_.get_executor()};
  beast::flat_buffer buffer_;
  std::optional<bhttp::request_parser<bhttp::string_body>> parser_;
};

}  // namespace

void OperatorHttp::Impl::accept() {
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
      socket.close(ignored);  // Full: the client sees the connection refused at once.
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

OperatorHttp::OperatorHttp(Options options, session::SessionManager& manager)
    : impl_(std::make_unique<Impl>(std::move(options), manager)) {
  if (!(impl_->options.frame_hz > 0.0 && impl_->options.frame_hz <= 100.0)) {
    throw std::runtime_error("operator page frame rate must be in (0, 100] Hz");
  }
  const tcp::endpoint at = listen_endpoint(impl_->options.listen, "http_listen");
  beast::error_code ec;
  impl_->acceptor.open(at.protocol(), ec);
  if (!ec) impl_->acceptor.set_option(net::socket_base::reuse_address(true), ec);
  if (!ec) impl_->acceptor.bind(at, ec);
  if (!ec) impl_->acceptor.listen(net::socket_base::max_listen_connections, ec);
  if (ec)
    throw std::runtime_error("cannot listen on " + impl_->options.listen + ": " + ec.message());
  impl_->accept();
  impl_->thread = std::thread([this] {
    session::name_this_thread("conav-http");
    // Best effort: a thread that cannot lower itself serves as it is.
    (void)session::set_this_thread_priority(impl_->options.priority);
    impl_->ioc.run();
  });
}

OperatorHttp::~OperatorHttp() {
  impl_->ioc.stop();
  impl_->thread.join();
}

int OperatorHttp::port() const { return impl_->acceptor.local_endpoint().port(); }

}  // namespace conav::http
