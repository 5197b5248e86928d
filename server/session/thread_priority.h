#pragma once

#include <optional>
#include <string>
#include <string_view>

namespace conav::session {

/// How a thread that is not a pilot's or a robot's stream runs (server.planner_priority,
/// server.background_priority; docs/threading.md measures them). On a box with fewer cores
/// than busy threads the kernel then runs guidance first:
///  - kNormal: as the streams (SCHED_OTHER, nice 0): planning competes with guidance;
///  - kBatch: SCHED_BATCH at nice 10: never preempts a stream on waking, and gets about a
///    tenth of a core's share against a busy stream; never starved;
///  - kIdle: SCHED_IDLE: runs only on time the streams leave (a weight of 3 against 1,024):
///    the least disturbance to guidance, at the risk of planning slowly on a saturated box.
enum class ThreadPriority { kNormal, kBatch, kIdle };

/// "normal", "batch" or "idle"; nullopt for anything else.
std::optional<ThreadPriority> parse_thread_priority(std::string_view text);
const char* to_string(ThreadPriority priority);

/// Gives the calling thread `priority` (Linux: per thread). Lowering needs no privilege;
/// returns an empty string, or why it failed (the thread then runs as it did).
std::string set_this_thread_priority(ThreadPriority priority);

/// Names the calling thread (at most 15 characters: top -H, ps -L, /proc/PID/task/TID/comm
/// show it; docs/threading.md lists the names).
void name_this_thread(const char* name);

}  // namespace conav::session
