#pragma once

#include <condition_variable>
#include <deque>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace conav::session {

/// Worker threads for planning, so that growing a tree never runs on a stream's thread and
/// never slows another session's guidance. Tasks run in submission order. stop() (and the
/// destructor) drops tasks not yet started and waits for the running ones.
class PlannerPool {
 public:
  /// @throws std::invalid_argument for zero threads.
  explicit PlannerPool(unsigned threads);
  ~PlannerPool();
  PlannerPool(const PlannerPool&) = delete;
  PlannerPool& operator=(const PlannerPool&) = delete;

  void submit(std::function<void()> task);
  /// Drops tasks not yet started, waits for the running ones, refuses new ones. Idempotent.
  void stop();
  /// Tasks waiting for a thread.
  std::size_t queued() const;

 private:
  void run();

  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<std::function<void()>> tasks_;
  bool stopping_ = false;
  std::vector<std::thread> threads_;
};

}  // namespace conav::session
