#include "clients/relay/link_relay.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <deque>
#include <random>
#include <stdexcept>
#include <thread>
#include <vector>

#include <boost/asio.hpp>

namespace conav::clients {
namespace {

namespace asio = boost::asio;
using asio::ip::tcp;
using Clock = std::chrono::steady_clock;

/// Bytes read but not yet written past which a direction stops reading (backpressure to the
/// sender, as a full link gives).
constexpr std::size_t kMaxHeldBytes = 1 << 20;

std::pair<std::string, std::string> split_host_port(const std::string& address) {
  const auto colon = address.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == address.size()) {
    throw std::runtime_error("'" + address + "' is not HOST:PORT");
  }
  std::string host = address.substr(0, colon);
  if (host.front() == '[' && host.back() == ']') host = host.substr(1, host.size() - 2);
  return {host, address.substr(colon + 1)};
}

Clock::duration ms(double milliseconds) {
  return std::chrono::duration_cast<Clock::duration>(
      std::chrono::duration<double, std::milli>(milliseconds));
}

}  // namespace

bool is_loopback_host(const std::string& host) {
  if (host == "localhost") return true;
  boost::system::error_code ec;
  const auto a = asio::ip::make_address(host, ec);
  return !ec && a.is_loopback();
}

struct LinkRelay::Impl {
  struct Connection;

  /// One direction of one connection: what was read, each chunk with its release time.
  struct Pipe {
    Impl& relay;
    tcp::socket& from;
    tcp::socket& to;
    std::atomic<std::uint64_t>& counter;
    std::shared_ptr<Connection> owner;  ///< Keeps both sockets alive while a handler runs.
    asio::steady_timer timer;
    std::deque<std::pair<Clock::time_point, std::vector<char>>> held;
    std::size_t held_bytes = 0;
    Clock::time_point link_free{};     ///< When the capped link has sent what it holds.
    Clock::time_point last_release{};  ///< Order is kept: no chunk overtakes another.
    std::array<char, 16384> buffer{};
    bool reading = false, writing = false, eof = false, finished = false;

    Pipe(Impl& r, tcp::socket& f, tcp::socket& t, std::atomic<std::uint64_t>& c)
        : relay(r), from(f), to(t), counter(c), timer(r.io) {}

    void read() {
      if (reading || eof || held_bytes >= kMaxHeldBytes) return;
      reading = true;
      from.async_read_some(asio::buffer(buffer), [this, keep = owner](auto ec, std::size_t n) {
        reading = false;
        if (ec) {
          eof = true;
          if (held.empty() && !writing) finish();
          return;
        }
        hold(n);
        read();
        write();
      });
    }

    void hold(std::size_t n) {
      const Impairment& m = relay.impairment;
      const auto now = Clock::now();
      Clock::time_point sent = now;
      if (m.kbps > 0.0) {  // A serial link: this chunk waits for the ones before it.
        sent = std::max(now, link_free) + ms(8.0 * static_cast<double>(n) / m.kbps);
        link_free = sent;
      }
      std::uniform_real_distribution<double> jitter(-m.jitter_ms, m.jitter_ms);
      const double delay_ms =
          std::max(0.0, m.delay_ms + (m.jitter_ms > 0 ? jitter(relay.rng) : 0.0));
      const auto release = std::max(last_release, sent + ms(delay_ms));
      last_release = release;
      held.emplace_back(release, std::vector<char>(buffer.begin(), buffer.begin() + n));
      held_bytes += n;
    }

    void write() {
      if (writing || held.empty()) return;
      writing = true;
      // Nothing crosses a link that is down; what waits goes once it is back.
      auto at = held.front().first;
      if (relay.in_cut(at)) at = relay.cut_end;
      timer.expires_at(at);
      timer.async_wait([this, keep = owner](auto ec) {
        if (ec) return;
        if (relay.in_cut(Clock::now())) {  // Released into a cut that began meanwhile.
          writing = false;
          write();
          return;
        }
        asio::async_write(to, asio::buffer(held.front().second),
                          [this, keep](auto wec, std::size_t n) {
                            writing = false;
                            if (wec) {
                              owner_close();
                              return;
                            }
                            counter += n;
                            held_bytes -= held.front().second.size();
                            held.pop_front();
                            read();  // Below the backpressure mark again, perhaps.
                            if (!held.empty()) {
                              write();
                            } else if (eof) {
                              finish();
                            }
                          });
      });
    }

    /// The source ended and everything it sent is through: pass the end on; once both ways
    /// have ended, the connection is closed.
    void finish() {
      boost::system::error_code ignored;
      to.shutdown(tcp::socket::shutdown_send, ignored);
      finished = true;
      if (owner && owner->up->finished && owner->down->finished) owner_close();
    }
    void owner_close();
  };

  struct Connection {
    tcp::socket client, server;
    std::unique_ptr<Pipe> up, down;
    explicit Connection(tcp::socket c, asio::io_context& io) : client(std::move(c)), server(io) {}
    /// Closes both ends and lets go of the pipes' references to this connection (the caller
    /// holds one of its own through the call).
    void close() {
      boost::system::error_code ignored;
      client.close(ignored);
      server.close(ignored);
      up->timer.cancel();
      down->timer.cancel();
      up->owner.reset();
      down->owner.reset();
    }
  };

  asio::io_context io;
  tcp::acceptor acceptor{io};
  tcp::endpoint target;
  Impairment impairment;
  std::mt19937_64 rng;
  Clock::time_point cut_begin{}, cut_end{};
  std::atomic<std::uint64_t> up_bytes{0}, down_bytes{0};
  std::vector<std::weak_ptr<Connection>> connections;  ///< Touched on the io thread only.
  std::thread thread;

  bool in_cut(Clock::time_point t) const {
    return impairment.cut_at_s >= 0.0 && t >= cut_begin && t < cut_end;
  }

  void accept() {
    acceptor.async_accept([this](auto ec, tcp::socket socket) {
      if (ec) return;  // Closed: the relay stops.
      auto c = std::make_shared<Connection>(std::move(socket), io);
      std::erase_if(connections, [](const auto& w) { return w.expired(); });
      connections.push_back(c);
      c->up = std::make_unique<Pipe>(*this, c->client, c->server, up_bytes);
      c->down = std::make_unique<Pipe>(*this, c->server, c->client, down_bytes);
      c->server.async_connect(target, [this, c](auto cec) {
        if (cec) {
          c->close();
          return;
        }
        boost::system::error_code ignored;
        c->client.set_option(tcp::no_delay(true), ignored);
        c->server.set_option(tcp::no_delay(true), ignored);
        c->up->owner = c;
        c->down->owner = c;
        c->up->read();
        c->down->read();
      });
      accept();
    });
  }
};

void LinkRelay::Impl::Pipe::owner_close() {
  if (const auto o = owner) o->close();  // A copy: close() drops the pipes' references.
}

LinkRelay::LinkRelay(const std::string& listen, const std::string& target,
                     const Impairment& impairment)
    : impl_(std::make_unique<Impl>()) {
  impl_->impairment = impairment;
  impl_->rng.seed(impairment.seed);
  const auto [lhost, lport] = split_host_port(listen);
  const auto [thost, tport] = split_host_port(target);
  for (const std::string& h : {lhost, thost}) {
    if (!is_loopback_host(h)) {
      throw std::runtime_error("conav-relay forwards loopback addresses only, not '" + h + "'");
    }
  }
  tcp::resolver resolver(impl_->io);
  boost::system::error_code ec;
  const auto targets = resolver.resolve(thost, tport, ec);
  if (ec || targets.empty())
    throw std::runtime_error("cannot resolve " + target + ": " + ec.message());
  impl_->target = *targets.begin();
  const auto listens = resolver.resolve(lhost, lport, ec);
  if (ec || listens.empty())
    throw std::runtime_error("cannot resolve " + listen + ": " + ec.message());
  const tcp::endpoint at = *listens.begin();
  impl_->acceptor.open(at.protocol(), ec);
  if (!ec) impl_->acceptor.set_option(tcp::acceptor::reuse_address(true), ec);
  if (!ec) impl_->acceptor.bind(at, ec);
  if (!ec) impl_->acceptor.listen(asio::socket_base::max_listen_connections, ec);
  if (ec) throw std::runtime_error("cannot listen on " + listen + ": " + ec.message());
  const auto start = Clock::now();
  impl_->cut_begin = start + ms(1e3 * std::max(0.0, impairment.cut_at_s));
  impl_->cut_end = impl_->cut_begin + ms(1e3 * std::max(0.0, impairment.cut_for_s));
  impl_->accept();
  impl_->thread = std::thread([this] { impl_->io.run(); });
}

LinkRelay::~LinkRelay() {
  impl_->io.stop();
  impl_->thread.join();
  // The io thread is gone: close what is still open from here, so both ends see the end.
  for (const auto& w : impl_->connections) {
    if (const auto c = w.lock()) c->close();
  }
}

std::string LinkRelay::address() const {
  const auto e = impl_->acceptor.local_endpoint();
  return e.address().to_string() + ":" + std::to_string(e.port());
}

std::chrono::steady_clock::time_point LinkRelay::cut_begin() const { return impl_->cut_begin; }
std::chrono::steady_clock::time_point LinkRelay::cut_end() const { return impl_->cut_end; }
std::uint64_t LinkRelay::bytes_up() const { return impl_->up_bytes; }
std::uint64_t LinkRelay::bytes_down() const { return impl_->down_bytes; }

}  // namespace conav::clients
