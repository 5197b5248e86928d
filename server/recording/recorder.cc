#include "server/recording/recorder.h"

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <set>
#include <stdexcept>

#include "proto/convert/geometry_wire.h"
#include "proto/convert/tree_wire.h"
#include "server/convert/session_wire.h"
#include "server/mcap/camera_image.h"

namespace conav::recording {
namespace {

using Channel = mcap::Topic;

std::uint64_t unix_ns_now() {
  return static_cast<std::uint64_t>(std::chrono::duration_cast<std::chrono::nanoseconds>(
                                        std::chrono::system_clock::now().time_since_epoch())
                                        .count());
}

std::chrono::nanoseconds period_of(double hz) {
  if (!(hz > 0.0 && hz <= 1000.0)) {
    throw std::runtime_error("recording snapshot rate must be in (0, 1000] Hz");
  }
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
      std::chrono::duration<double>(1.0 / hz));
}

bool exists(const std::string& path) {
  struct stat st {};
  return ::lstat(path.c_str(), &st) == 0;
}

}  // namespace

struct Recorder::File {
  std::string session_id;  ///< Not the session itself: a finished file must not keep it alive.
  std::string path;
  std::unique_ptr<mcap::RecordingWriter> writer;
  std::uint64_t event_cursor = 0;
  planning::NodeId path_id = planning::kNoNode;
  bool tree_written = false;
  std::string obstacles, sensed;  ///< The last written, serialized (written again on change).
};

Recorder::Recorder(Options options, session::SessionManager& manager, const session::Clock& clock,
                   Log log)
    : options_(std::move(options)),
      manager_(manager),
      clock_(clock),
      log_(std::move(log)),
      clock_at_start_(clock.now()),
      unix_ns_at_start_(unix_ns_now()),
      snapshot_period_(period_of(options_.snapshot_hz)) {
  struct stat st {};
  if (::stat(options_.dir.c_str(), &st) != 0 || !S_ISDIR(st.st_mode) ||
      ::access(options_.dir.c_str(), W_OK) != 0) {
    throw std::runtime_error("recording.dir " + options_.dir + " is not a writable directory");
  }
}

Recorder::~Recorder() {
  {
    const std::lock_guard lock(stop_mutex_);
    stop_ = true;
  }
  stop_cv_.notify_all();
  if (thread_.joinable()) thread_.join();
  tick(false);  // What came last.
  for (auto& [id, f] : files_) close_file(*f, "");
}

bool Recorder::wants(const session::Session& s) const {
  return options_.all_sessions || s.settings().record;
}

std::uint64_t Recorder::log_ns() const {
  const auto since =
      std::chrono::duration_cast<std::chrono::nanoseconds>(clock_.now() - clock_at_start_);
  return unix_ns_at_start_ + static_cast<std::uint64_t>(std::max<std::int64_t>(0, since.count()));
}

void Recorder::queue(const session::Session& s, Channel channel,
                     const google::protobuf::Message& m) {
  const std::uint64_t now = log_ns();
  // Serialized outside the lock (the streams share it) into this thread's own buffer.
  thread_local std::string data;
  m.SerializeToString(&data);
  const std::lock_guard lock(queue_mutex_);
  if (queued_ >= options_.max_queued) {
    dropped_.fetch_add(1, std::memory_order_relaxed);
    return;
  }
  if (queued_ == queue_.size()) queue_.emplace_back();
  Queued& q = queue_[queued_++];
  q.session_id.assign(s.id());
  q.channel = channel;
  q.log_ns = now;
  q.data.assign(data);
}

void Recorder::on_pilot(const session::Session& s, const v1::PilotCommand& command,
                        const v1::GuidanceReply& reply) {
  if (!wants(s)) return;
  queue(s, Channel::kPilotCommand, command);
  queue(s, Channel::kGuidance, reply);
}

void Recorder::on_robot(const session::Session& s, const v1::RobotState& state,
                        const v1::DriveCommand& drive) {
  if (!wants(s)) return;
  queue(s, Channel::kRobotState, state);
  queue(s, Channel::kDrive, drive);
}

void Recorder::on_scan(const session::Session& s, const v1::LaserScan& scan) {
  if (wants(s)) queue(s, Channel::kScan, scan);
}

void Recorder::on_camera(const session::Session& s, const v1::CameraFrame& frame) {
  if (!wants(s)) return;
  const session::TimePoint now = clock_.now();
  {
    const std::lock_guard lock(camera_mutex_);
    const auto it = camera_kept_.find(s.id());
    const auto gap = std::chrono::duration<double>(1.0 / options_.camera_fps);
    if (it != camera_kept_.end() && now - it->second < gap) return;
    camera_kept_[s.id()] = now;
  }
  queue(s, Channel::kCamera, mcap::compressed_image(frame));
}

Recorder::Stats Recorder::stats() const {
  const std::lock_guard lock(stats_mutex_);
  Stats s = stats_;
  s.dropped = dropped_.load(std::memory_order_relaxed);
  return s;
}

std::map<std::string, std::string> Recorder::files() const {
  const std::lock_guard lock(stats_mutex_);
  return paths_;
}

void Recorder::turn() {
  const session::TimePoint now = clock_.now();
  const bool snapshots = first_turn_ || now >= next_snapshot_;
  if (snapshots) {
    // A late pass takes one snapshot, not the ones it missed, and the next is a period after
    // it (not due at once).
    next_snapshot_ += snapshot_period_;
    if (first_turn_ || next_snapshot_ <= now) next_snapshot_ = now + snapshot_period_;
    first_turn_ = false;
  }
  tick(snapshots);
}

void Recorder::start() {
  if (!thread_.joinable()) {
    thread_ = std::thread([this] {
      session::name_this_thread("conav-recorder");
      if (const std::string problem = session::set_this_thread_priority(options_.priority);
          !problem.empty()) {
        log_("its thread keeps its priority: " + problem, true);
      }
      run();
    });
  }
}

void Recorder::run() {
  for (;;) {
    turn();
    // Waits are measured on the clock (the snapshot due) but slept on the steady clock: the
    // condition variable's own.
    const auto until_snapshot = next_snapshot_ - clock_.now();
    const auto wait = std::clamp<std::chrono::nanoseconds>(
        std::chrono::duration_cast<std::chrono::nanoseconds>(until_snapshot),
        std::chrono::nanoseconds::zero(), options_.period);
    std::unique_lock lock(stop_mutex_);
    if (stop_cv_.wait_for(lock, wait, [this] { return stop_; })) return;
  }
}

Recorder::File* Recorder::file_for(const std::shared_ptr<session::Session>& s) {
  if (auto it = files_.find(s->id()); it != files_.end()) return it->second.get();
  auto f = std::make_unique<File>();
  f->session_id = s->id();
  f->path = options_.dir + "/" + s->id() + ".mcap";
  for (int n = 1; exists(f->path); ++n) {
    f->path = options_.dir + "/" + s->id() + "." + std::to_string(n) + ".mcap";
  }
  try {
    const geometry::Scenario& sc = s->scenario();
    const auto pose = [](const geometry::Pose2& p) {
      return std::to_string(p.x) + " " + std::to_string(p.y) + " " + std::to_string(p.theta);
    };
    f->writer = mcap::open_recording(
        f->path, options_.format,
        {{"session_id", s->id()},
         {"map_id", s->map_id()},
         {"start", pose(sc.start)},
         {"goal", pose(sc.goal)},
         {"d_safe_m2", std::to_string(s->settings().guidance.cbf.d_safe_m2)},
         {"goal_tolerance_m", std::to_string(s->settings().guidance.goal_tolerance_m)},
         {"unknown_free", sc.map.grid && sc.map.grid->grid().unknown_free ? "true" : "false"},
         {"replica", manager_.replica_name()}});
    // With a grid, its cells: a recording holds all it takes to replay the session.
    write(*f, Channel::kMap, log_ns(),
          convert::to_proto_with_cells(sc.map, s->map_id()).SerializeAsString());
  } catch (const std::exception& e) {
    log_("recording of session " + s->id() + " stopped: " + e.what(), true);
    const std::lock_guard lock(stats_mutex_);
    ++stats_.failed;
    f->writer.reset();
  }
  {
    const std::lock_guard lock(stats_mutex_);
    paths_[s->id()] = f->path;
    if (f->writer) ++stats_.open_files;
  }
  if (f->writer) log_("recording session " + s->id() + " to " + f->path, false);
  return files_.emplace(s->id(), std::move(f)).first->second.get();
}

void Recorder::write(File& f, Channel channel, std::uint64_t log_ns, const std::string& data) {
  if (!f.writer) return;  // Stopped.
  try {
    const std::uint64_t before = f.writer->bytes_written();
    f.writer->write(channel, log_ns, data);
    const std::uint64_t after = f.writer->bytes_written();
    {
      const std::lock_guard lock(stats_mutex_);
      ++stats_.messages;
      stats_.bytes += after - before;
    }
    if (options_.max_file_bytes > 0 && after > options_.max_file_bytes) {
      close_file(f, "it reached recording.max_file_mb");
    }
  } catch (const std::exception& e) {
    f.writer.reset();  // Its destructor tries to end the file; the disk may not allow it.
    log_("recording of session " + f.session_id + " stopped: " + e.what() +
             "; the session goes on unrecorded",
         true);
    const std::lock_guard lock(stats_mutex_);
    ++stats_.failed;
    --stats_.open_files;
  }
}

void Recorder::close_file(File& f, const std::string& why) {
  if (!f.writer) return;
  const std::uint64_t before = f.writer->bytes_written();
  try {
    f.writer->close();
    if (!why.empty()) {
      log_("recording of session " + f.session_id + " stopped: " + why, true);
    }
  } catch (const std::exception& e) {
    log_("recording of session " + f.session_id + " could not be finished: " + e.what(), true);
  }
  {
    const std::lock_guard camera_lock(camera_mutex_);  // Its camera's pace goes with it.
    camera_kept_.erase(f.session_id);
  }
  const std::lock_guard lock(stats_mutex_);
  stats_.bytes += f.writer->bytes_written() - before;
  --stats_.open_files;
  if (!why.empty()) ++stats_.failed;
  f.writer.reset();
}

void Recorder::tick(bool snapshots) {
  std::size_t count = 0;
  {
    const std::lock_guard lock(queue_mutex_);
    batch_.swap(queue_);
    count = queued_;
    queued_ = 0;
  }
  std::map<std::string, std::shared_ptr<session::Session>> live;
  for (std::shared_ptr<session::Session>& s : manager_.all()) {
    if (!s->closed() && wants(*s)) live.emplace(s->id(), std::move(s));
  }
  for (std::size_t i = 0; i < count; ++i) {
    const Queued& q = batch_[i];
    auto it = live.find(q.session_id);
    File* f = nullptr;
    if (it != live.end()) {
      f = file_for(it->second);
    } else if (auto open = files_.find(q.session_id); open != files_.end()) {
      f = open->second.get();  // It closed since: what it sent last is still its own.
    }
    if (f) write(*f, q.channel, q.log_ns, q.data);
  }
  if (snapshots) {
    for (const auto& [id, s] : live) {
      File& f = *file_for(s);
      if (!f.writer) continue;
      const std::uint64_t now = log_ns();
      const session::Snapshot snap = s->snapshot(&f.event_cursor);
      const bool new_path = snap.info.path_id != f.path_id;
      const std::vector<geometry::Pose2> path =
          new_path ? s->current_path() : std::vector<geometry::Pose2>{};
      v1::SessionSnapshot out;
      convert::fill(snap, path, &out);
      write(f, Channel::kSnapshot, now, out.SerializeAsString());
      if (new_path) {
        f.path_id = snap.info.path_id;
        v1::TreeResponse p;
        *p.mutable_path() = out.path();
        if (snap.info.path_id != planning::kNoNode) p.set_start_node(snap.info.path_id);
        write(f, Channel::kPath, now, p.SerializeAsString());
      }
      v1::UpdateObstaclesRequest given, sensed;
      *given.mutable_obstacles() = out.obstacles();
      *sensed.mutable_obstacles() = out.sensed_obstacles();
      sensed.set_sensed(true);
      for (auto [msg, last] : {std::pair{&given, &f.obstacles}, std::pair{&sensed, &f.sensed}}) {
        std::string bytes = msg->SerializeAsString();
        if (bytes != *last) {
          write(f, Channel::kObstacles, now, bytes);
          *last = std::move(bytes);
        }
      }
      if (!f.tree_written) {
        if (const auto tree = s->tree()) {
          v1::TreeResponse t;
          convert::fill(*tree, s->current_path(), &t);
          write(f, Channel::kTree, now, t.SerializeAsString());
          f.tree_written = true;
        }
      }
    }
  }
  // Sessions that ended (closed, expired, handed over): their files are finished and
  // forgotten (what comes for them later is dropped). A live session whose recording stopped
  // keeps its entry, so that it is not opened again.
  for (auto it = files_.begin(); it != files_.end();) {
    if (live.contains(it->first)) {
      ++it;
      continue;
    }
    close_file(*it->second, "");
    it = files_.erase(it);
  }
}

}  // namespace conav::recording
