#include "server/session/planner_pool.h"

#include <stdexcept>

namespace conav::session {

PlannerPool::PlannerPool(unsigned threads) {
  if (threads == 0) throw std::invalid_argument("planner pool: needs at least one thread");
  for (unsigned i = 0; i < threads; ++i) threads_.emplace_back([this] { run(); });
}

PlannerPool::~PlannerPool() { stop(); }

void PlannerPool::stop() {
  {
    const std::lock_guard lock(mutex_);
    stopping_ = true;
    tasks_.clear();
  }
  wake_.notify_all();
  for (std::thread& t : threads_) {
    if (t.joinable()) t.join();
  }
}

void PlannerPool::submit(std::function<void()> task) {
  {
    const std::lock_guard lock(mutex_);
    if (stopping_) return;
    tasks_.push_back(std::move(task));
  }
  wake_.notify_one();
}

std::size_t PlannerPool::queued() const {
  const std::lock_guard lock(mutex_);
  return tasks_.size();
}

void PlannerPool::run() {
  for (;;) {
    std::function<void()> task;
    {
      std::unique_lock lock(mutex_);
      wake_.wait(lock, [&] { return stopping_ || !tasks_.empty(); });
      if (stopping_) return;
      task = std::move(tasks_.front());
      tasks_.pop_front();
    }
    task();
  }
}

}  // namespace conav::session
