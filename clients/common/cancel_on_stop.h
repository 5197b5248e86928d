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
class CancelOnStop {
 public:
  CancelOnStop(grpc::ClientContext& ctx, const std::atomic<bool>& stop)
      : thread_([this, &ctx, &stop] {
          while (!stop && !done_) std::this_thread::sleep_for(std::chrono::milliseconds(20));
          if (stop) ctx.TryCancel();
        }) {}
  ~CancelOnStop() {
    done_ = true;
    thread_.join();
  }
  CancelOnStop(const CancelOnStop&) = delete;
  CancelOnStop& operator=(const CancelOnStop&) = delete;

 private:
  std::atomic<bool> done_{false};
  std::thread thread_;
};

}  // namespace conav::clients
