#include "server/session/thread_priority.h"

#include <pthread.h>
#include <sched.h>
#include <sys/resource.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace conav::session {
namespace {

/// Weight 110 against a nice-0 stream's 1,024: about a tenth of a contended core.
constexpr int kBatchNice = 10;

}  // namespace

std::optional<ThreadPriority> parse_thread_priority(std::string_view text) {
  if (text == "normal") return ThreadPriority::kNormal;
  if (text == "batch") return ThreadPriority::kBatch;
  if (text == "idle") return ThreadPriority::kIdle;
  return std::nullopt;
}

const char* to_string(ThreadPriority priority) {
  switch (priority) {
    case ThreadPriority::kNormal:
      return "normal";
    case ThreadPriority::kBatch:
      return "batch";
    case ThreadPriority::kIdle:
      return "idle";
  }
  return "normal";
}

std::string set_this_thread_priority(ThreadPriority priority) {
  if (priority == ThreadPriority::kNormal) return {};  // As the thread was made.
  // On Linux, pid 0 in sched_setscheduler and a thread id in setpriority name one thread,
  // not the process: only this thread changes.
  const sched_param zero{};
  const int policy = priority == ThreadPriority::kIdle ? SCHED_IDLE : SCHED_BATCH;
  if (sched_setscheduler(0, policy, &zero) != 0) {
    return std::string("sched_setscheduler: ") + std::strerror(errno);
  }
  // SCHED_BATCH counts the nice value (SCHED_IDLE ignores it).
  if (priority == ThreadPriority::kBatch &&
      setpriority(PRIO_PROCESS, static_cast<id_t>(gettid()), kBatchNice) != 0) {
    return std::string("setpriority: ") + std::strerror(errno);
  }
  return {};
}

void name_this_thread(const char* name) { (void)pthread_setname_np(pthread_self(), name); }

}  // namespace conav::session
