#include "server/recording/recorder.h"

#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <thread>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "server/core/planning/plan_tree.h"
#include "server/mcap/mcap_reader.h"
#include "server/mcap/recording_topics.h"

namespace conav::recording {
namespace {

using namespace std::chrono_literals;
using ::testing::ElementsAre;
using ::testing::HasSubstr;

std::uint64_t unix_ns() {
  return static_cast<std::uint64_t>(std::chrono::duration_cast<std::chrono::nanoseconds>(
                                        std::chrono::system_clock::now().time_since_epoch())
                                        .count());
}

/// A folder of its own for each test, removed after it.
class RecorderTest : public ::testing::Test {
 protected:
  RecorderTest() : manager_(params(), clock_) {
    dir_ = std::filesystem::temp_directory_path() /
           ("conav_recorder_test_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  ~RecorderTest() override { std::filesystem::remove_all(dir_); }

  static session::ServerParams params() {
    planning::silence_planner_info_logs();
    session::ServerParams p;
    p.planner.max_nodes = 300;
    p.max_tree_nodes = 1000;
    return p;
  }
  session::SessionManager::Created create(bool record) {
    const geometry::Scenario s = geometry::builtin_scenario("default");
    const session::ServerParams& p = manager_.params();
    return manager_.create({"default", s.start, s.goal, p.planner, p.guidance, record});
  }
  Recorder::Options options(double snapshot_hz = 10.0) const {
    Recorder::Options o;
    o.dir = dir_.string();
    o.snapshot_hz = snapshot_hz;
    return o;
  }
  Recorder::Log log() {
    return
        [this](const std::string& line, bool error) { (error ? errors_ : lines_).push_back(line); };
  }
  /// Log times of `topic`'s messages, relative to the first message of the file.
  static std::vector<std::uint64_t> log_times(const mcap::McapFile& f, const std::string& topic,
                                              std::uint64_t zero) {
    std::uint16_t id = 0;
    if (f.channel(topic, &id) == nullptr) return {};
    std::vector<std::uint64_t> out;
    for (const auto& m : f.messages) {
      if (m.channel_id == id) out.push_back(m.log_time_ns - zero);
    }
    return out;
  }

  session::ManualClock clock_;
  session::SessionManager manager_;
  std::filesystem::path dir_;
  std::vector<std::string> lines_, errors_;
};

v1::PilotCommand command(std::uint64_t seq) {
  v1::PilotCommand c;
  c.set_seq(seq);
  return c;
}

// Breaking it looks like: snapshots on the wall clock (counts that depend on how long the
// test took), a late pass catching up with a burst of snapshots, or log times that are not
// the clock's (a stream message stamped at the pass, not when it was handed over).
TEST_F(RecorderTest, LogTimesAndSnapshotsAreTheClocks) {
  const auto created = create(true);
  const std::uint64_t before = unix_ns();
  std::optional<Recorder> r;
  r.emplace(options(10.0), manager_, clock_, log());
  const std::uint64_t after = unix_ns();

  r->turn();  // t = 0: the file opens, the map and a first snapshot.
  clock_.advance(30ms);
  r->on_pilot(*created.session, command(1), v1::GuidanceReply{});
  r->turn();  // 30 ms: no snapshot due (one each 100 ms).
  clock_.advance(70ms);
  r->turn();  // 100 ms: the second.
  clock_.advance(50ms);
  r->turn();  // 150 ms: none.
  clock_.advance(1000ms);
  r->turn();  // 1,150 ms: a late pass takes one, not the ten it missed.
  clock_.advance(10ms);
  r->on_pilot(*created.session, command(2), v1::GuidanceReply{});
  r->turn();  // 1,160 ms: the next is due at 1,250 ms.
  r.reset();  // What is queued written; the file closed.

  ASSERT_TRUE(errors_.empty()) << errors_.front();
  const mcap::McapFile f = mcap::read_mcap((dir_ / (created.id + ".mcap")).string());
  ASSERT_TRUE(f.complete);
  const std::vector<std::uint64_t> maps = log_times(f, mcap::kMapTopic, 0);
  ASSERT_EQ(maps.size(), 1U);
  const std::uint64_t zero = maps.front();
  // The Unix time at construction, moved on by the clock alone.
  EXPECT_GE(zero, before);
  EXPECT_LE(zero, after);
  EXPECT_THAT(log_times(f, mcap::kSnapshotTopic, zero),
              ElementsAre(0U, 100'000'000U, 1'150'000'000U));
  EXPECT_THAT(log_times(f, mcap::kPilotCommandTopic, zero),
              ElementsAre(30'000'000U, 1'160'000'000U));
  EXPECT_THAT(log_times(f, mcap::kGuidanceTopic, zero), ElementsAre(30'000'000U, 1'160'000'000U));
}

// Breaking it looks like: an unrecorded session getting a file, a closed session's file left
// open (no footer until the server stops), or a stats() that does not count what was written.
TEST_F(RecorderTest, OnlyRecordedSessionsAndAClosedOnesFileIsFinishedAtTheNextPass) {
  const auto recorded = create(true);
  const auto other = create(false);
  Recorder r(options(), manager_, clock_, log());
  r.on_pilot(*recorded.session, command(1), v1::GuidanceReply{});
  r.on_pilot(*other.session, command(1), v1::GuidanceReply{});
  r.turn();
  EXPECT_EQ(r.stats().open_files, 1U);
  EXPECT_THAT(r.files(),
              ElementsAre(std::pair{recorded.id, (dir_ / (recorded.id + ".mcap")).string()}));
  EXPECT_FALSE(std::filesystem::exists(dir_ / (other.id + ".mcap")));

  recorded.session->close();
  clock_.advance(10ms);
  r.turn();
  EXPECT_EQ(r.stats().open_files, 0U);
  const mcap::McapFile f = mcap::read_mcap(r.files().at(recorded.id));
  EXPECT_TRUE(f.complete);
  EXPECT_EQ(f.summary_message_count, r.stats().messages);
  EXPECT_EQ(log_times(f, mcap::kPilotCommandTopic, 0).size(), 1U);
}

// Breaking it looks like: a stream thread that waits for room, or a full queue that grows.
TEST_F(RecorderTest, AFullQueueDropsNewMessagesAndCountsThem) {
  const auto created = create(true);
  Recorder::Options o = options();
  o.max_queued = 3;
  Recorder r(o, manager_, clock_, log());
  for (std::uint64_t seq = 1; seq <= 3; ++seq) {
    r.on_pilot(*created.session, command(seq), v1::GuidanceReply{});  // Two messages each.
  }
  EXPECT_EQ(r.stats().dropped, 3U);
  r.turn();
  clock_.advance(10ms);
  r.on_pilot(*created.session, command(4), v1::GuidanceReply{});  // Room again after a pass.
  EXPECT_EQ(r.stats().dropped, 3U);
}

// Breaking it looks like: a recorder that writes only when turned by hand (the server's).
TEST_F(RecorderTest, StartedItsOwnThreadWritesWithoutBeingTurned) {
  session::SteadyClock steady;
  session::SessionManager manager(params(), steady);
  const geometry::Scenario s = geometry::builtin_scenario("default");
  const auto created = manager.create(
      {"default", s.start, s.goal, manager.params().planner, manager.params().guidance, true});
  Recorder::Options o = options(1000.0);
  o.period = 1ms;
  Recorder r(o, manager, steady, log());
  r.start();
  r.on_pilot(*created.session, command(1), v1::GuidanceReply{});
  const auto deadline = std::chrono::steady_clock::now() + 20s;
  while (r.stats().messages < 4 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(2ms);  // Map, snapshot, command, reply at least.
  }
  EXPECT_GE(r.stats().messages, 4U);
}

TEST_F(RecorderTest, AFolderThatCannotBeWrittenOrABadRateIsRefused) {
  Recorder::Options o = options();
  o.dir = (dir_ / "missing").string();
  try {
    Recorder r(o, manager_, clock_, log());
    ADD_FAILURE() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("not a writable directory"));
  }
  o = options(0.0);
  EXPECT_THROW(Recorder(o, manager_, clock_, log()), std::runtime_error);
}

}  // namespace
}  // namespace conav::recording
