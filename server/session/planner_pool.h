#pragma once

#include <condition_variable>
#include <cstdint>
#include <functional>
#include <map>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "server/session/thread_priority.h"

namespace conav::session {

/// Worker threads for planning, so that growing a tree never runs on a stream's thread and
/// never slows another session's guidance. The queue is bounded and fair between owners (API
/// keys): the next task comes from the owner served least recently, so one owner's burst
/// cannot starve another's session; an owner's own tasks run in submission order. stop() (and
/// the destructor) drops tasks not yet started and waits for the running ones.
class PlannerPool {
 public:
  /// The threads run at `priority` (set_this_thread_priority) so that guidance comes first.
  /// @throws std::invalid_argument for zero threads or a zero queue.
  explicit PlannerPool(unsigned threads, std::size_t max_queued = 256,
                       ThreadPriority priority = ThreadPriority::kNormal);
  ~PlannerPool();
  PlannerPool(const PlannerPool&) = delete;
  PlannerPool& operator=(const PlannerPool&) = delete;

  /// Queues `task` for `owner`; false when the queue is full (or the pool stopped).
  bool submit(const std::string& owner, std::function<void()> task);
  /// Drops tasks not yet started, waits for the running ones, refuses new ones. Idempotent.
  void stop();
  /// Tasks waiting for a thread.
  std::size_t queued() const;

 private:
  void run();

  struct Owner {
    std::vector<std::function<void()>> tasks;  ///< In order; `next` is the first not taken.
    std::size_t next = 0;
    std::uint64_t served = 0;  ///< When it last had a task started (0: never).
  };
  const std::size_t max_queued_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::map<std::string, Owner> owners_;
  std::size_t queued_ = 0;
  std::uint64_t clock_ = 0;
  bool stopping_ = false;
  std::vector<std::thread> threads_;
};

}  // namespace conav::session
