#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "conav/v1/conav.pb.h"
#include "server/mcap/recording_writer.h"
#include "server/session/clock.h"
#include "server/session/session_manager.h"
#include "server/session/thread_priority.h"

namespace conav::recording {

/// Records sessions to MCAP files, one per session (DIR/SESSION_ID.mcap; .1.mcap, .2.mcap, ...
/// when a restarted server records it again). Stream threads only hand their messages over
/// (on_pilot, on_robot, on_scan: serialize and queue, never wait); one recorder thread writes them,
/// takes the session's snapshots (and from them the obstacles and the path when they change)
/// at `snapshot_hz`, the tree once it is there, and closes a session's file when the session
/// ends. A file that cannot be written (a full disk) stops that session's recording with one
/// log line; the session goes on.
///
/// Time is the Clock's: messages' log times are the Unix time at construction plus the
/// Clock's time since (so they never step back when the wall clock is set), and snapshots
/// come every 1 / snapshot_hz of it. The passes run on a thread of their own (start()), or
/// are called by tests with a ManualClock (turn()); not both.
class Recorder {
 public:
  struct Options {
    std::string dir;            ///< Must exist and be writable.
    bool all_sessions = false;  ///< Else only sessions created with `record`.
    double snapshot_hz = 20.0;
    double camera_fps = 5.0;               ///< Camera frames kept a second (recording.camera_fps).
    std::size_t max_queued = 100'000;      ///< Messages waiting; past it new ones are dropped.
    std::uint64_t max_file_bytes = 0;      ///< A recording stops past this size; 0: no limit.
    std::chrono::milliseconds period{50};  ///< How often the thread writes.
    /// The writing thread's (streams first: it never holds one up).
    session::ThreadPriority priority = session::ThreadPriority::kNormal;
    /// The files' profile (recording.profile) and its choices.
    mcap::RecordingOptions format;
  };
  struct Stats {
    std::uint64_t messages = 0;  ///< Written.
    std::uint64_t dropped = 0;   ///< Queue full.
    std::uint64_t bytes = 0;     ///< Written to files so far.
    std::size_t open_files = 0;
    std::uint64_t failed = 0;  ///< Recordings stopped by a write error or the size limit.
  };
  using Log = std::function<void(const std::string& line, bool error)>;

  /// @throws std::runtime_error when `options.dir` is not a writable directory. The manager
  /// and the clock must outlive the recorder.
  Recorder(Options options, session::SessionManager& manager, const session::Clock& clock, Log log);
  /// Ends the thread, writes what is queued and closes every file.
  ~Recorder();
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;

  /// Whether `session` is recorded.
  bool wants(const session::Session& session) const;
  void on_pilot(const session::Session& s, const v1::PilotCommand& command,
                const v1::GuidanceReply& reply);
  void on_robot(const session::Session& s, const v1::RobotState& state,
                const v1::DriveCommand& drive);
  /// A robot's scan, as UpdateObstacles took it (the service's thread: queued only).
  void on_scan(const session::Session& s, const v1::LaserScan& scan);
  /// A robot's camera frame, kept at most camera_fps a second, as foxglove.CompressedImage.
  void on_camera(const session::Session& s, const v1::CameraFrame& frame);
  Stats stats() const;
  /// One pass at the clock's now: the queue written, the snapshots taken when one is due
  /// (the first pass takes them), ended sessions' files closed.
  void turn();
  /// Passes every `period` (and at each snapshot) on a thread of their own until the
  /// recorder is destroyed.
  void start();
  /// The files written so far, by session id (the newest for each).
  std::map<std::string, std::string> files() const;

 private:
  using Channel = mcap::Topic;
  /// Reused: its strings keep their capacity from one pass to the next, so handing a message
  /// over allocates nothing once the queue has been as long before.
  struct Queued {
    std::string session_id;
    Channel channel = Channel::kPilotCommand;
    std::uint64_t log_ns = 0;
    std::string data;
  };
  struct File;  // One session's recording.

  void queue(const session::Session& s, Channel channel, const google::protobuf::Message& m);
  void run();
  void tick(bool snapshots);
  std::uint64_t log_ns() const;
  File* file_for(const std::shared_ptr<session::Session>& s);
  void write(File& f, Channel channel, std::uint64_t log_ns, const std::string& data);
  void close_file(File& f, const std::string& why);

  const Options options_;
  session::SessionManager& manager_;
  const session::Clock& clock_;
  const Log log_;
  const session::TimePoint clock_at_start_;
  const std::uint64_t unix_ns_at_start_;
  const std::chrono::nanoseconds snapshot_period_;
  session::TimePoint next_snapshot_{};  // turn()'s own.
  bool first_turn_ = true;

  mutable std::mutex queue_mutex_;
  // The first queued_ of queue_ wait; tick() swaps it with batch_ (the recorder thread's),
  // so the two vectors and their strings go back and forth and are never freed.
  std::vector<Queued> queue_;
  std::size_t queued_ = 0;
  std::vector<Queued> batch_;
  std::atomic<std::uint64_t> dropped_{0};
  std::mutex camera_mutex_;
  std::map<std::string, session::TimePoint> camera_kept_;  ///< By session: the last kept.

  // The recorder thread's own (stats_mutex_ guards what stats()/files() read).
  std::map<std::string, std::unique_ptr<File>> files_;
  mutable std::mutex stats_mutex_;
  Stats stats_;
  std::map<std::string, std::string> paths_;

  std::mutex stop_mutex_;
  std::condition_variable stop_cv_;
  bool stop_ = false;
  std::thread thread_;
};

}  // namespace conav::recording
