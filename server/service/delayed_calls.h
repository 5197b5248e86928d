#pragma once

#include <chrono>
#include <condition_variable>
#include <functional>
#include <map>
#include <mutex>
#include <thread>

namespace conav::service {

/// Runs functions after a delay on a thread of its own, so that a call answered late (a
/// throttled authentication failure) never holds a gRPC completion thread. run_all_now()
/// (and the destructor) runs what is still waiting at once: at shutdown every call is answered.
class DelayedCalls {
 public:
  DelayedCalls();
  ~DelayedCalls();
  DelayedCalls(const DelayedCalls&) = delete;
  DelayedCalls& operator=(const DelayedCalls&) = delete;

  void run_after(std::chrono::milliseconds delay, std::function<void()> f);
  void run_all_now();

 private:
  void loop();

  std::mutex mutex_;
  std::condition_variable wake_;
  std::multimap<std::chrono::steady_clock::time_point, std::function<void()>> due_;
  bool stopping_ = false;
  std::thread thread_;
};

}  // namespace conav::service
