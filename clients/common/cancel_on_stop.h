#pragma once

#include <atomic>
#include <chrono>
#include <thread>

#include <grpcpp/grpcpp.h>

namespace conav::clients {

/// A blocking Read waits for the next message however long none comes (a robot without a
/// camera), and a blocking Write waits while the link is full: only a cancel ends them when
/// the client stops. Cancels `ctx` once `stop` turns true (checked every 20 ms), for as long
/// as this lives.
///
/// With a `silence` bound, for a stream whose every message has a reply: also cancels when
/// touch() (a reply came) was not called for that long. A server that went silent, or a
/// connection gRPC did not see close, would otherwise hold the client in Read for good (the
/// chaos run's robot waited on one for minutes, SIGTERM unanswered); cancelled, the stream
/// ends CANCELLED and the client asks again.
class CancelOnStop {
 public:
  using Clock = std::chrono::steady_clock;

  CancelOnStop(grpc::ClientContext& ctx, const std::atomic<bool>& stop,
               std::chrono::milliseconds silence = std::chrono::milliseconds(0))
      : last_(Clock::now().time_since_epoch().count()), thread_([this, &ctx, &stop, silence] {
          while (!stop && !done_) {
            std::this_thread::sleep_for(std::chrono::milliseconds(20));
            if (silence.count() > 0 &&
                Clock::now() - Clock::time_point(Clock::duration(last_.load())) > silence) {
              ctx.TryCancel();
              return;
            }
          }
          if (stop) ctx.TryCancel();
        }) {}
  ~CancelOnStop() {
    done_ = true;
    thread_.join();
  }
  CancelOnStop(const CancelOnStop&) = delete;
  CancelOnStop& operator=(const CancelOnStop&) = delete;

  /// A reply came: the silence is counted from now.
  void touch() { last_ = Clock::now().time_since_epoch().count(); }

 private:
  std::atomic<Clock::rep> last_;
  std::atomic<bool> done_{false};
  std::thread thread_;
};

}  // namespace conav::clients
