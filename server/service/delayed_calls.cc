#include "server/service/delayed_calls.h"

#include <vector>

#include "server/session/thread_priority.h"

namespace conav::service {

DelayedCalls::DelayedCalls()
    : thread_([this] {
        session::name_this_thread("conav-delayed");
        loop();
      }) {}

DelayedCalls::~DelayedCalls() {
  {
    const std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  thread_.join();
  run_all_now();
}

void DelayedCalls::run_after(std::chrono::milliseconds delay, std::function<void()> f) {
  {
    const std::lock_guard lock(mutex_);
    due_.emplace(std::chrono::steady_clock::now() + delay, std::move(f));
  }
  wake_.notify_all();
}

void DelayedCalls::run_all_now() {
  std::vector<std::function<void()>> now;
  {
    const std::lock_guard lock(mutex_);
    for (auto& [when, f] : due_) now.push_back(std::move(f));
    due_.clear();
  }
  for (auto& f : now) f();
}

void DelayedCalls::loop() {
  std::unique_lock lock(mutex_);
  while (!stopping_) {
    if (due_.empty()) {
      wake_.wait(lock);
      continue;
    }
    const auto first = due_.begin()->first;
    if (std::chrono::steady_clock::now() < first) {
      wake_.wait_until(lock, first);
      continue;
    }
    std::function<void()> f = std::move(due_.begin()->second);
    due_.erase(due_.begin());
    lock.unlock();
    f();  // Outside the lock: it calls into gRPC.
    lock.lock();
  }
}

}  // namespace conav::service
