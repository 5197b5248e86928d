#include "server/foxglove/foxglove_server.h"

#include <chrono>
#include <cmath>
#include <deque>
#include <map>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>
#include <unordered_map>

#include <spdlog/spdlog.h>
#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/core/detail/base64.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <nlohmann/json.hpp>

#include "server/foxglove/foxglove_scene.h"
#include "server/http/listen_endpoint.h"
#include "server/mcap/camera_image.h"
#include "server/mcap/descriptor_set.h"

namespace conav::foxglove_ws {

namespace beast = boost::beast;
namespace bhttp = beast::http;
namespace websocket = beast::websocket;
namespace net = boost::asio;
using tcp = net::ip::tcp;
using nlohmann::json;

namespace {

/// The names clients ask for: the spec's, and the one Foxglove's SDK-based bridges use.
constexpr const char* kSubprotocols[] = {"foxglove.websocket.v1", "foxglove.sdk.v1"};

enum Kind { kScene, kRobot, kForce, kGuidance, kCommand, kScan, kCamera, kKinds };
constexpr const char* kKindNames[kKinds] = {"scene",   "robot", "force", "guidance",
                                            "command", "scan",  "camera"};
const google::protobuf::Descriptor* descriptor_of(Kind k) {
  switch (k) {
    case kScene:
    case kForce:
      return foxglove::SceneUpdate::descriptor();
    case kRobot:
      return foxglove::PoseInFrame::descriptor();
    case kGuidance:
      return v1::GuidanceReply::descriptor();
    case kCommand:
      return v1::PilotCommand::descriptor();
    case kScan:
      return foxglove::LaserScan::descriptor();
    case kCamera:
      return foxglove::CompressedImage::descriptor();
    case kKinds:
      break;
  }
  return nullptr;
}

std::string base64(const std::string& bytes) {
  std::string out(beast::detail::base64::encoded_size(bytes.size()), '\0');
  out.resize(beast::detail::base64::encode(out.data(), bytes.data(), bytes.size()));
  return out;
}

std::uint64_t unix_ns() {
  return static_cast<std::uint64_t>(std::chrono::duration_cast<std::chrono::nanoseconds>(
                                        std::chrono::system_clock::now().time_since_epoch())
                                        .count());
}

struct Channel {
  std::uint32_t id = 0;
  std::string topic, schema_name, schema;  ///< schema: base64 FileDescriptorSet.
  std::string session_id;                  ///< Empty: /tf, every session's.
  Kind kind = kScene;

  json advertised() const {
    return {{"id", id},
            {"topic", topic},
            {"encoding", "protobuf"},
            {"schemaName", schema_name},
            {"schema", schema},
            {"schemaEncoding", "protobuf"}};
  }
};

/// A session's latest pilot exchange, left by its stream.
struct Slot {
  std::string command, reply;
  std::uint64_t ns = 0;
  bool fresh = false;
};

}  // namespace

class Client;

struct FoxgloveServer::Impl {
  struct SessionChannels {
    std::weak_ptr<session::Session> session;
    std::uint32_t ids[kKinds] = {};
    planning::NodeId path_id = planning::kNoNode;
    bool had_tree = false;
    std::string live_key;
  };

  Options options;
  session::SessionManager& manager;
  net::io_context ioc{1};
  tcp::acceptor acceptor{ioc};
  net::steady_timer tick_timer{ioc};
  std::thread thread;
  std::atomic<int> port{0};

  // The io thread's own.
  std::set<std::shared_ptr<Client>> clients;
  std::size_t connections = 0;
  std::map<std::uint32_t, Channel> channels;
  std::map<std::string, SessionChannels> sessions;
  std::uint32_t next_channel = 1;
  std::uint32_t tf_channel = 0;
  const std::string session_id = std::to_string(unix_ns());

  std::atomic<int> exchange_subscribers{0};
  std::atomic<int> scan_subscribers{0};
  std::atomic<int> camera_subscribers{0};
  std::atomic<std::uint64_t> dropped{0};
  std::atomic<std::size_t> client_count{0};
  std::mutex slots_mutex;
  std::unordered_map<std::string, Slot> slots;

  Impl(Options o, session::SessionManager& m) : options(std::move(o)), manager(m) {}
  void accept();
  void schedule_tick();
  void tick();
  std::uint32_t add_channel(std::string topic, const google::protobuf::Descriptor* d,
                            std::string session, Kind kind) {
    Channel c{next_channel++,     std::move(topic),
              d->full_name(),     base64(mcap::descriptor_set(d)),
              std::move(session), kind};
    const std::uint32_t id = c.id;
    channels.emplace(id, std::move(c));
    return id;
  }
  json advertise_all() const {
    json list = json::array();
    for (const auto& [id, c] : channels) list.push_back(c.advertised());
    return {{"op", "advertise"}, {"channels", list}};
  }
  void sync_sessions();
  void send_to_subscribers(std::uint32_t channel, std::uint64_t ns, const std::string& payload);
  bool subscribed(std::uint32_t channel) const;
  void count_exchange_subscribers();
};

/// One Foxglove client: its subscriptions and its bounded queue of frames.
class Client : public std::enable_shared_from_this<Client> {
 public:
  Client(tcp::socket socket, FoxgloveServer::Impl& impl)
      : stream_(std::move(socket)), impl_(impl) {}

  void start() {
    stream_.expires_after(std::chrono::seconds(10));
    bhttp::async_read(stream_, buffer_, request_,
                      [self = shared_from_this()](beast::error_code ec, std::size_t) {
                        if (!ec) self->on_request();
                      });
  }
  /// Subscription id for `channel`, or none.
  std::optional<std::uint32_t> subscription(std::uint32_t channel) const {
    const auto it = by_channel_.find(channel);
    if (it == by_channel_.end()) return std::nullopt;
    return it->second;
  }
  bool subscribes_to_kind(Kind k) const {
    for (const auto& [channel, sub] : by_channel_) {
      const auto c = impl_.channels.find(channel);
      if (c != impl_.channels.end() && c->second.kind == k && !c->second.session_id.empty()) {
        return true;
      }
    }
    return false;
  }
  void send_json(const json& j) {
    enqueue(j.dump(-1, ' ', false, json::error_handler_t::replace), true);
  }
  void send_data(std::uint32_t sub, std::uint64_t ns, const std::string& payload) {
    std::string frame;
    frame.reserve(13 + payload.size());
    frame.push_back('\x01');
    for (int i = 0; i < 4; ++i) frame.push_back(static_cast<char>((sub >> (8 * i)) & 0xff));
    for (int i = 0; i < 8; ++i) frame.push_back(static_cast<char>((ns >> (8 * i)) & 0xff));
    frame.append(payload);
    enqueue(std::move(frame), false);
  }
  void status(int level, const std::string& message) {
    send_json({{"op", "status"}, {"level", level}, {"message", message}});
  }
  /// The channel is gone: its subscription with it.
  void forget(std::uint32_t channel) {
    if (const auto it = by_channel_.find(channel); it != by_channel_.end()) {
      subs_.erase(it->second);
      by_channel_.erase(it);
    }
  }

 private:
  void on_request() {
    if (!websocket::is_upgrade(request_)) {
      refuse(bhttp::status::bad_request,
             "conav-server's Foxglove WebSocket endpoint: open it in Foxglove "
             "(Open connection, Foxglove WebSocket, ws://HOST:PORT)\n");
      return;
    }
    const std::string offered(request_[bhttp::field::sec_websocket_protocol]);
    std::string chosen;
    for (const char* name : kSubprotocols) {
      for (std::size_t at = 0; at <= offered.size();) {
        const std::size_t comma = std::min(offered.find(',', at), offered.size());
        std::string token = offered.substr(at, comma - at);
        token.erase(0, token.find_first_not_of(' '));
        token.erase(token.find_last_not_of(' ') + 1);
        if (chosen.empty() && token == name) chosen = name;
        at = comma + 1;
      }
    }
    if (chosen.empty()) {
      refuse(bhttp::status::bad_request,
             "no subprotocol this server speaks was offered: foxglove.websocket.v1 or "
             "foxglove.sdk.v1\n");
      return;
    }
    if (impl_.connections >= impl_.options.max_connections) {
      refuse(bhttp::status::service_unavailable, "too many Foxglove clients\n");
      return;
    }
    ++impl_.connections;
    counted_ = true;
    stream_.expires_never();
    ws_.emplace(std::move(stream_));
    ws_->set_option(websocket::stream_base::timeout::suggested(beast::role_type::server));
    ws_->set_option(websocket::stream_base::decorator([chosen](websocket::response_type& res) {
      res.set(bhttp::field::sec_websocket_protocol, chosen);
      res.set(bhttp::field::server, "conav-server");
    }));
    ws_->read_message_max(64 * 1024);
    ws_->async_accept(request_, [self = shared_from_this()](beast::error_code ec) {
      if (ec) return;
      self->impl_.clients.insert(self);
      self->impl_.client_count = self->impl_.clients.size();
      self->send_json({{"op", "serverInfo"},
                       {"name", self->impl_.options.name},
                       {"capabilities", json::array()},
                       {"metadata", {{"replica", self->impl_.manager.replica_name()}}},
                       {"sessionId", self->impl_.session_id}});
      self->send_json(self->impl_.advertise_all());
      self->read();
    });
  }

  void refuse(bhttp::status status, const std::string& body) {
    auto res = std::make_shared<bhttp::response<bhttp::string_body>>(status, request_.version());
    res->set(bhttp::field::content_type, "text/plain");
    res->body() = body;
    res->prepare_payload();
    res->keep_alive(false);
    bhttp::async_write(stream_, *res,
                       [self = shared_from_this(), res](beast::error_code, std::size_t) {
                         beast::error_code ec;
                         self->stream_.socket().shutdown(tcp::socket::shutdown_both, ec);
                       });
  }

  void read() {
    ws_->async_read(in_, [self = shared_from_this()](beast::error_code ec, std::size_t) {
      if (ec) {
        self->gone();
        return;
      }
      if (!self->ws_->got_text()) {
        self->status(2, "this server takes no binary messages (no clientPublish)");
      } else {
        self->on_message(beast::buffers_to_string(self->in_.data()));
      }
      self->in_.consume(self->in_.size());
      self->read();
    });
  }

  void on_message(const std::string& text) {
    json j;
    try {
      j = json::parse(text);
    } catch (const json::exception&) {
      status(2, "not JSON: every text message is a JSON object with an \"op\"");
      return;
    }
    const std::string op = j.is_object() ? j.value("op", "") : "";
    try {
      if (op == "subscribe") {
        for (const json& s : j.at("subscriptions"))
          subscribe(s.at("id").get<std::uint32_t>(), s.at("channelId").get<std::uint32_t>());
      } else if (op == "unsubscribe") {
        for (const json& id : j.at("subscriptionIds")) {
          const auto it = subs_.find(id.get<std::uint32_t>());
          if (it == subs_.end()) {
            status(1, "no subscription " + id.dump());
            continue;
          }
          by_channel_.erase(it->second);
          subs_.erase(it);
        }
        impl_.count_exchange_subscribers();
      } else {
        status(1, "op '" + op +
                      "' is not supported by this server (it offers subscribe and "
                      "unsubscribe)");
      }
    } catch (const json::exception& e) {
      status(2, "malformed " + op + ": " + e.what());
    }
  }

  void subscribe(std::uint32_t id, std::uint32_t channel) {
    const auto c = impl_.channels.find(channel);
    if (c == impl_.channels.end()) {
      status(2, "no channel " + std::to_string(channel));
      return;
    }
    if (subs_.contains(id)) {
      status(2, "subscription id " + std::to_string(id) + " is in use");
      return;
    }
    if (by_channel_.contains(channel)) {
      status(1, "channel " + std::to_string(channel) + " is subscribed already");
      return;
    }
    subs_[id] = channel;
    by_channel_[channel] = id;
    impl_.count_exchange_subscribers();
    // A new scene subscriber gets the whole scene now; updates only carry what changes.
    if (c->second.kind == kScene && !c->second.session_id.empty()) {
      const auto known = impl_.sessions.find(c->second.session_id);
      if (const auto s = known == impl_.sessions.end() ? nullptr : known->second.session.lock()) {
        const std::uint64_t ns = unix_ns();
        send_data(id, ns, full_scene(*s, s->snapshot(), ns).SerializeAsString());
      }
    }
  }

  void enqueue(std::string bytes, bool text) {
    if (closed_) return;
    // Past either bound the oldest that is not being written goes: a slow client gets fewer,
    // never late (camera frames make the bytes' bound the one that matters).
    queued_bytes_ += bytes.size();
    queue_.emplace_back(std::move(bytes), text);
    const std::size_t keep = writing_ ? 1 : 0;
    while (queue_.size() > keep + 1 && (queue_.size() > impl_.options.max_queued ||
                                        queued_bytes_ > impl_.options.max_queued_bytes)) {
      queued_bytes_ -= queue_[keep].first.size();
      queue_.erase(queue_.begin() + static_cast<std::ptrdiff_t>(keep));
      impl_.dropped.fetch_add(1, std::memory_order_relaxed);
    }
    if (!writing_) write_next();
  }
  void write_next() {
    if (queue_.empty() || !ws_ || closed_) return;
    writing_ = true;
    ws_->text(queue_.front().second);
    ws_->async_write(net::buffer(queue_.front().first),
                     [self = shared_from_this()](beast::error_code ec, std::size_t) {
                       // The front was this write's buffer: it stayed until now.
                       self->writing_ = false;
                       self->queued_bytes_ -= self->queue_.front().first.size();
                       self->queue_.pop_front();
                       if (ec || self->closed_) {
                         self->gone();
                         return;
                       }
                       self->write_next();
                     });
  }
  /// The connection ended (a read or write failed, or the client closed it). A write still
  /// in flight keeps its buffer, the queue's front, until its handler runs.
  void gone() {
    if (!writing_) {
      queue_.clear();
      queued_bytes_ = 0;
    }
    if (closed_) return;
    closed_ = true;
    if (writing_) {
      queue_.erase(queue_.begin() + 1, queue_.end());
      queued_bytes_ = queue_.front().first.size();
    }
    subs_.clear();
    by_channel_.clear();
    if (counted_) --impl_.connections;
    impl_.clients.erase(shared_from_this());
    impl_.client_count = impl_.clients.size();
    impl_.count_exchange_subscribers();
  }

  beast::tcp_stream stream_;
  std::optional<websocket::stream<beast::tcp_stream>> ws_;
  FoxgloveServer::Impl& impl_;
  beast::flat_buffer buffer_, in_;
  bhttp::request<bhttp::string_body> request_;
  std::map<std::uint32_t, std::uint32_t> subs_;        ///< subscription -> channel
  std::map<std::uint32_t, std::uint32_t> by_channel_;  ///< channel -> subscription
  std::deque<std::pair<std::string, bool>> queue_;     ///< bytes, text
  std::size_t queued_bytes_ = 0;                       ///< Of queue_'s bytes.
  bool writing_ = false, closed_ = false, counted_ = false;
};

void FoxgloveServer::Impl::accept() {
  acceptor.async_accept([this](beast::error_code ec, tcp::socket socket) {
    if (ec == net::error::operation_aborted) return;
    if (!ec) std::make_shared<Client>(std::move(socket), *this)->start();
    accept();
  });
}

void FoxgloveServer::Impl::schedule_tick() {
  tick_timer.expires_after(std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double>(1.0 / options.rate_hz)));
  tick_timer.async_wait([this](beast::error_code ec) {
    if (ec) return;
    tick();
    schedule_tick();
  });
}

bool FoxgloveServer::Impl::subscribed(std::uint32_t channel) const {
  for (const auto& c : clients) {
    if (c->subscription(channel)) return true;
  }
  return false;
}

void FoxgloveServer::Impl::count_exchange_subscribers() {
  int n = 0, scans = 0, cameras = 0;
  for (const auto& c : clients) {
    n += c->subscribes_to_kind(kGuidance) || c->subscribes_to_kind(kCommand);
    scans += c->subscribes_to_kind(kScan);
    cameras += c->subscribes_to_kind(kCamera);
  }
  exchange_subscribers = n;
  scan_subscribers = scans;
  camera_subscribers = cameras;
}

void FoxgloveServer::Impl::send_to_subscribers(std::uint32_t channel, std::uint64_t ns,
                                               const std::string& payload) {
  for (const auto& c : clients) {
    if (const auto sub = c->subscription(channel)) c->send_data(*sub, ns, payload);
  }
}

void FoxgloveServer::Impl::sync_sessions() {
  std::set<std::string> live;
  json added = json::array();
  for (const std::shared_ptr<session::Session>& s : manager.all()) {
    if (s->closed()) continue;
    live.insert(s->id());
    if (sessions.contains(s->id())) continue;
    SessionChannels& sc = sessions[s->id()];
    sc.session = s;
    for (int k = 0; k < kKinds; ++k) {
      sc.ids[k] = add_channel("/conav/" + s->id() + "/" + kKindNames[k],
                              descriptor_of(static_cast<Kind>(k)), s->id(), static_cast<Kind>(k));
      added.push_back(channels.at(sc.ids[k]).advertised());
    }
  }
  json removed = json::array();
  for (auto it = sessions.begin(); it != sessions.end();) {
    if (live.contains(it->first)) {
      ++it;
      continue;
    }
    for (const std::uint32_t id : it->second.ids) {
      removed.push_back(id);
      channels.erase(id);
      for (const auto& c : clients) c->forget(id);
    }
    {
      const std::lock_guard lock(slots_mutex);
      slots.erase(it->first);
    }
    it = sessions.erase(it);
  }
  for (const auto& c : clients) {
    if (!added.empty()) c->send_json({{"op", "advertise"}, {"channels", added}});
    if (!removed.empty()) c->send_json({{"op", "unadvertise"}, {"channelIds", removed}});
  }
  if (!removed.empty()) count_exchange_subscribers();
}

void FoxgloveServer::Impl::tick() {
  sync_sessions();
  if (clients.empty()) return;
  const std::uint64_t ns = unix_ns();
  std::map<std::string, Slot> exchanges;
  {
    const std::lock_guard lock(slots_mutex);
    for (auto& [id, slot] : slots) {
      if (!slot.fresh) continue;
      exchanges[id] = slot;
      slot.fresh = false;
    }
  }
  foxglove::FrameTransforms tf;
  const bool want_tf = subscribed(tf_channel);
  for (auto& [id, sc] : sessions) {
    const std::shared_ptr<session::Session> s = sc.session.lock();
    if (!s) continue;
    bool any = want_tf;
    for (const std::uint32_t c : sc.ids) any = any || subscribed(c);
    if (!any) continue;
    const session::Snapshot snap = s->snapshot();
    if (want_tf) tf.MergeFrom(robot_transform(*s, snap, ns));
    if (subscribed(sc.ids[kRobot])) {
      send_to_subscribers(sc.ids[kRobot], ns, robot_pose(snap, ns).SerializeAsString());
    }
    if (subscribed(sc.ids[kForce])) {
      send_to_subscribers(sc.ids[kForce], ns, force_arrow(*s, snap, ns).SerializeAsString());
    }
    const bool new_path = snap.info.path_id != sc.path_id;
    const bool new_tree = !sc.had_tree && snap.info.tree_nodes > 0;
    std::string key = live_entity_key(snap);
    if ((new_path || new_tree || key != sc.live_key) && subscribed(sc.ids[kScene])) {
      send_to_subscribers(sc.ids[kScene], ns,
                          scene_changes(*s, snap, ns, new_path, new_tree).SerializeAsString());
    }
    sc.path_id = snap.info.path_id;
    sc.had_tree = sc.had_tree || new_tree;
    sc.live_key = std::move(key);
    if (const auto e = exchanges.find(id); e != exchanges.end()) {
      send_to_subscribers(sc.ids[kGuidance], e->second.ns, e->second.reply);
      send_to_subscribers(sc.ids[kCommand], e->second.ns, e->second.command);
    }
  }
  if (want_tf && tf.transforms_size() > 0)
    send_to_subscribers(tf_channel, ns, tf.SerializeAsString());
}

FoxgloveServer::FoxgloveServer(Options options, session::SessionManager& manager)
    : impl_(std::make_shared<Impl>(std::move(options), manager)) {
  Impl& i = *impl_;
  if (!(i.options.rate_hz > 0 && i.options.rate_hz <= 1000)) {
    throw std::runtime_error("foxglove rate must be in (0, 1000] Hz");
  }
  const tcp::endpoint endpoint = http::listen_endpoint(i.options.listen, "foxglove_listen");
  beast::error_code ec;
  i.acceptor.open(endpoint.protocol(), ec);
  if (!ec) i.acceptor.set_option(net::socket_base::reuse_address(true), ec);
  if (!ec) i.acceptor.bind(endpoint, ec);
  if (!ec) i.acceptor.listen(net::socket_base::max_listen_connections, ec);
  if (ec) {
    throw std::runtime_error("cannot listen on " + i.options.listen + ": " + ec.message());
  }
  i.port = i.acceptor.local_endpoint().port();
  i.tf_channel = i.add_channel("/tf", foxglove::FrameTransforms::descriptor(), "", kRobot);
  i.accept();
  i.schedule_tick();
  i.thread = std::thread([&i] {
    session::name_this_thread("conav-foxglove");
    (void)session::set_this_thread_priority(i.options.priority);
    // A handler that throws costs its own work, never the server: log it and go on.
    for (;;) {
      try {
        i.ioc.run();
        return;
      } catch (const std::exception& e) {
        spdlog::error("Foxglove endpoint: {}", e.what());
      }
    }
  });
}

FoxgloveServer::~FoxgloveServer() {
  impl_->ioc.stop();
  if (impl_->thread.joinable()) impl_->thread.join();
}

int FoxgloveServer::port() const { return impl_->port; }

std::uint64_t FoxgloveServer::dropped() const { return impl_->dropped.load(); }

std::size_t FoxgloveServer::clients() const { return impl_->client_count.load(); }

void FoxgloveServer::on_pilot(const session::Session& s, const v1::PilotCommand& command,
                              const v1::GuidanceReply& reply) {
  Impl& i = *impl_;
  if (i.exchange_subscribers.load(std::memory_order_relaxed) == 0) return;
  thread_local std::string c, r;
  command.SerializeToString(&c);
  reply.SerializeToString(&r);
  const std::uint64_t ns = unix_ns();
  const std::lock_guard lock(i.slots_mutex);
  Slot& slot = i.slots[s.id()];
  slot.command.assign(c);
  slot.reply.assign(r);
  slot.ns = ns;
  slot.fresh = true;
}

void FoxgloveServer::on_camera(const session::Session& s, const v1::CameraFrame& frame) {
  if (impl_->camera_subscribers.load(std::memory_order_relaxed) == 0) return;
  post(s.id(), kCamera, unix_ns(), mcap::compressed_image(frame).SerializeAsString());
}

void FoxgloveServer::on_scan(const session::Session& s, const v1::LaserScan& scan) {
  if (impl_->scan_subscribers.load(std::memory_order_relaxed) == 0) return;
  // Scans come at the laser's rate (tens a second) from unary calls, not the streams: each
  // goes to the endpoint's thread as it is, for its subscribers' bounded queues.
  const std::uint64_t ns = unix_ns();
  post(s.id(), kScan, ns, laser_scan(scan, ns).SerializeAsString());
}

void FoxgloveServer::post(const std::string& session_id, int kind, std::uint64_t ns,
                          std::string payload) {
  net::post(impl_->ioc, [impl = std::weak_ptr<Impl>(impl_), id = session_id, kind, ns,
                         payload = std::move(payload)] {
    const auto i = impl.lock();
    if (!i) return;
    const auto sc = i->sessions.find(id);
    if (sc != i->sessions.end()) i->send_to_subscribers(sc->second.ids[kind], ns, payload);
  });
}

}  // namespace conav::foxglove_ws
