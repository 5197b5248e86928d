#include "server/session/planner_pool.h"

#include <cstdio>
#include <stdexcept>

namespace conav::session {

PlannerPool::PlannerPool(unsigned threads, std::size_t max_queued, ThreadPriority priority)
    : max_queued_(max_queued) {
  if (threads == 0) throw std::invalid_argument("planner pool: needs at least one thread");
  if (max_queued == 0) throw std::invalid_argument("planner pool: needs room for one task");
  for (unsigned i = 0; i < threads; ++i) {
    threads_.emplace_back([this, priority] {
      name_this_thread("conav-planner");
      // Planning goes on at the thread's old priority: said once per thread, not fatal.
      if (const std::string problem = set_this_thread_priority(priority); !problem.empty()) {
        std::fprintf(stderr, "planner pool: a thread keeps its priority: %s\n", problem.c_str());
      }
      run();
    });
  }
}

PlannerPool::~PlannerPool() { stop(); }

void PlannerPool::stop() {
  {
    const std::lock_guard lock(mutex_);
    stopping_ = true;
    owners_.clear();
    queued_ = 0;
  }
  wake_.notify_all();
  for (std::thread& t : threads_) {
    if (t.joinable()) t.join();
  }
}

bool PlannerPool::submit(const std::string& owner, std::function<void()> task) {
  {
    const std::lock_guard lock(mutex_);
    if (stopping_ || queued_ >= max_queued_) return false;
    owners_[owner].tasks.push_back(std::move(task));
    ++queued_;
  }
  wake_.notify_one();
  return true;
}

std::size_t PlannerPool::queued() const {
  const std::lock_guard lock(mutex_);
  return queued_;
}

void PlannerPool::run() {
  for (;;) {
    std::function<void()> task;
    {
      std::unique_lock lock(mutex_);
      wake_.wait(lock, [&] { return stopping_ || queued_ > 0; });
      if (stopping_) return;
      // The owner with work that was served least recently.
      auto pick = owners_.end();
      for (auto it = owners_.begin(); it != owners_.end(); ++it) {
        if (it->second.next == it->second.tasks.size()) continue;
        if (pick == owners_.end() || it->second.served < pick->second.served) pick = it;
      }
      Owner& o = pick->second;
      task = std::move(o.tasks[o.next++]);
      o.served = ++clock_;
      --queued_;
      if (o.next == o.tasks.size()) {  // Drained: keep only when it was served.
        o.tasks.clear();
        o.next = 0;
      }
    }
    task();
  }
}

}  // namespace conav::session
