// The session store's contract, run against every back end: SQLite (a file in a temporary
// folder) and PostgreSQL (a server the suite starts). A third back end passes these first.
#include <sqlite3.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <memory>
#include <thread>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "server/core/geometry/distance_field.h"
#include "server/core/geometry/scenario.h"
#include "server/session/credentials.h"
#include "server/store/grid_rows.h"
#include "server/store/migrations.h"
#include "server/store/open_store.h"
#include "server/store/postgres_store.h"
#include "server/store/sqlite_store.h"
#include "tests/support/dependency.h"
#include "tests/support/postgres_server.h"

namespace conav::store {
namespace {

using session::MapRecord;
using session::SessionRecord;
using session::SessionStore;
using session::StoreBatch;
using session::StoreError;
using ::testing::HasSubstr;

/// One back end's place: it opens stores there and reaches behind them with raw SQL.
class Backend {
 public:
  virtual ~Backend() = default;
  virtual std::unique_ptr<SessionStore> open() = 0;
  virtual void sql(const std::string& statement) = 0;
  /// The first column of the first row a query gives.
  virtual std::string value(const std::string& query) = 0;
  /// SQL that makes inserting a session with id 'refused' fail.
  virtual std::string refuse_trigger() const = 0;
};

class SqliteBackend final : public Backend {
 public:
  SqliteBackend() {
    dir_ = std::filesystem::temp_directory_path() /
           ("conav-store-test-" + std::to_string(::getpid()) + "-" + std::to_string(counter_++));
    std::filesystem::create_directories(dir_);
  }
  ~SqliteBackend() override { std::filesystem::remove_all(dir_); }
  std::unique_ptr<SessionStore> open() override { return open_store(url()); }
  std::string url() const { return "sqlite://" + (dir_ / "sessions.db").string(); }
  void sql(const std::string& statement) override {
    sqlite3* db = nullptr;
    ASSERT_EQ(sqlite3_open((dir_ / "sessions.db").c_str(), &db), SQLITE_OK);
    char* error = nullptr;
    const int rc = sqlite3_exec(db, statement.c_str(), nullptr, nullptr, &error);
    const std::string why = error ? error : "";
    sqlite3_free(error);
    sqlite3_close(db);
    ASSERT_EQ(rc, SQLITE_OK) << why;
  }
  std::string value(const std::string& query) override {
    sqlite3* db = nullptr;
    EXPECT_EQ(sqlite3_open((dir_ / "sessions.db").c_str(), &db), SQLITE_OK);
    std::string out;
    sqlite3_exec(
        db, query.c_str(),
        [](void* to, int, char** row, char**) {
          *static_cast<std::string*>(to) = row[0] ? row[0] : "";
          return 1;  // The first row is enough.
        },
        &out, nullptr);
    sqlite3_close(db);
    return out;
  }
  std::string refuse_trigger() const override {
    return "CREATE TRIGGER refuse BEFORE INSERT ON sessions WHEN NEW.id = 'refused' "
           "BEGIN SELECT RAISE(ABORT, 'refused by a trigger'); END";
  }

 private:
  static inline int counter_ = 0;
  std::filesystem::path dir_;
};

class PostgresBackend final : public Backend {
 public:
  /// One server for the whole suite (started by the first test that needs it), stopped by
  /// the test environment's TearDown.
  static testing::PostgresServer& server() {
    if (!server_) server_ = std::make_unique<testing::PostgresServer>();
    return *server_;
  }
  static void stop_server() { server_.reset(); }
  PostgresBackend() {
    // Each test starts from an empty database.
    server().psql(
        "DROP TABLE IF EXISTS sessions, maps, leases, grids, conav_schema CASCADE; "
        "DROP FUNCTION IF EXISTS refuse() CASCADE;");
  }
  std::unique_ptr<SessionStore> open() override { return open_store(server().url()); }
  void sql(const std::string& statement) override { server().psql(statement); }
  std::string value(const std::string& query) override {
    std::string out = server().psql(query);
    out = out.substr(0, out.find('\n'));
    return out;
  }
  std::string refuse_trigger() const override {
    return "CREATE FUNCTION refuse() RETURNS trigger AS $$ BEGIN "
           "IF NEW.id = 'refused' THEN RAISE EXCEPTION 'refused by a trigger'; END IF; "
           "RETURN NEW; END $$ LANGUAGE plpgsql; "
           "CREATE TRIGGER refuse BEFORE INSERT ON sessions FOR EACH ROW EXECUTE FUNCTION refuse()";
  }

 private:
  static inline std::unique_ptr<testing::PostgresServer> server_;
};

class StopPostgres final : public ::testing::Environment {
 public:
  void TearDown() override { PostgresBackend::stop_server(); }
};
const auto* const kStopPostgres = ::testing::AddGlobalTestEnvironment(new StopPostgres);

SessionRecord record(const std::string& id, double x = 1.0) {
  const geometry::Scenario s = geometry::builtin_scenario("default");
  SessionRecord r;
  r.id = id;
  r.token_hash = session::to_hex(session::hash_secret("t" + id));
  r.watch_hash = session::to_hex(session::hash_secret("w" + id));
  r.owner = "ops";
  r.map_id = "default";
  r.map = s.map;
  r.start = s.start;
  r.goal = s.goal;
  r.tree_start = s.start;
  r.state = session::SessionState::kReady;
  r.path_id = 42;
  r.robot_pose = {x, 1.0 / 3.0, 0.1};
  r.obstacles = {{1, {{5.0, 5.0}, 0.3, {0.1, 0.2}}}};
  r.written_unix_s = 1.7e9;
  return r;
}

enum class Kind { kSqlite, kPostgres };

class StoreContractTest : public ::testing::TestWithParam<Kind> {
 protected:
  void SetUp() override {
    if (GetParam() == Kind::kPostgres) {
      CONAV_REQUIRE(testing::have_postgres_server(), "a PostgreSQL server (postgresql-15)");
      backend_ = std::make_unique<PostgresBackend>();
    } else {
      backend_ = std::make_unique<SqliteBackend>();
    }
  }
  std::unique_ptr<Backend> backend_;
};

TEST_P(StoreContractTest, AFreshStoreIsMigratedAndReopeningKeepsEverything) {
  {
    auto store = backend_->open();
    EXPECT_EQ(store->schema_version(), latest_schema_version());
    store->apply({{record("s1")}, {}, {{"map-1", "room", "ops", record("s1").map}}, {}});
  }
  auto again = backend_->open();  // Migrations find nothing to do.
  EXPECT_EQ(again->schema_version(), latest_schema_version());
  ASSERT_EQ(again->load_sessions(nullptr).size(), 1u);
  EXPECT_EQ(again->load_maps().size(), 1u);
}

TEST_P(StoreContractTest, RecordsComeBackByteForByte) {
  auto store = backend_->open();
  const SessionRecord r = record("s1", 0.1 + 0.2);
  store->apply({{r}, {}, {}, {}});
  const std::optional<SessionRecord> back = store->load_session("s1");
  ASSERT_TRUE(back);
  EXPECT_EQ(session::to_json(*back), session::to_json(r));
  EXPECT_FALSE(store->load_session("nobody"));
}

TEST_P(StoreContractTest, APutReplacesARemoveDeletesAndLoadingIsInIdOrder) {
  auto store = backend_->open();
  store->apply({{record("s2"), record("s1"), record("s3")}, {}, {}, {}});
  store->apply({{record("s1", 7.0)}, {"s3", "never-there"}, {}, {}});
  const std::vector<SessionRecord> all = store->load_sessions(nullptr);
  ASSERT_EQ(all.size(), 2u);
  EXPECT_EQ(all[0].id, "s1");
  EXPECT_EQ(all[0].robot_pose.x, 7.0);
  EXPECT_EQ(all[1].id, "s2");
  store->apply({});  // An empty batch is nothing.
  EXPECT_EQ(store->load_sessions(nullptr).size(), 2u);
}

TEST_P(StoreContractTest, MapsArePutAndRemoved) {
  auto store = backend_->open();
  const geometry::Map m = geometry::builtin_scenario("trap").map;
  store->apply({{}, {}, {{"map-b", "b", "ops", m}, {"map-a", "a", "eve", m}}, {}});
  store->apply({{}, {}, {}, {"map-b"}});
  const std::vector<MapRecord> maps = store->load_maps();
  ASSERT_EQ(maps.size(), 1u);
  EXPECT_EQ(maps[0].id, "map-a");
  EXPECT_EQ(maps[0].owner, "eve");
  EXPECT_EQ(maps[0].map.obstacles.size(), m.obstacles.size());
}

TEST_P(StoreContractTest, ABatchIsAllOrNothing) {
  auto store = backend_->open();
  store->apply({{record("s1")}, {}, {}, {}});
  backend_->sql(backend_->refuse_trigger());
  try {
    store->apply({{record("s0"), record("refused")}, {"s1"}, {}, {}});
    FAIL() << "the trigger refused it";
  } catch (const StoreError& e) {
    EXPECT_THAT(e.what(), HasSubstr("refused by a trigger"));
  }
  const std::vector<SessionRecord> all = store->load_sessions(nullptr);
  ASSERT_EQ(all.size(), 1u) << "neither s0 written nor s1 removed";
  EXPECT_EQ(all[0].id, "s1");
  store->apply({{record("s0")}, {}, {}, {}});  // And the store works on.
  EXPECT_EQ(store->load_sessions(nullptr).size(), 2u);
}

TEST_P(StoreContractTest, AnUnreadableRowIsSkippedNamedAndKept) {
  auto store = backend_->open();
  store->apply({{record("s1")}, {}, {}, {}});
  backend_->sql(
      "INSERT INTO sessions (id, owner, state, written_unix_s, record) "
      "VALUES ('s-bad', 'ops', 'ready', 0, '{\"schema\": 1, \"id\": 5}')");
  std::vector<std::string> unreadable;
  const std::vector<SessionRecord> all = store->load_sessions(&unreadable);
  ASSERT_EQ(all.size(), 1u);
  EXPECT_EQ(unreadable, std::vector<std::string>{"s-bad"});
  EXPECT_THROW(store->load_session("s-bad"), StoreError);
  EXPECT_EQ(store->load_sessions(nullptr).size(), 1u);
}

TEST_P(StoreContractTest, AStoreFromANewerServerIsRefused) {
  backend_->open();
  backend_->sql("UPDATE conav_schema SET version = 99");
  try {
    backend_->open();
    FAIL() << "opened a schema it does not know";
  } catch (const StoreError& e) {
    EXPECT_THAT(e.what(), HasSubstr("99"));
    EXPECT_THAT(e.what(), HasSubstr("newer"));
  }
}

TEST_P(StoreContractTest, TwoServersOnOneStoreSeeEachOthersWrites) {
  auto a = backend_->open();
  auto b = backend_->open();
  a->apply({{record("s-a")}, {}, {}, {}});
  b->apply({{record("s-b")}, {}, {}, {}});
  EXPECT_EQ(a->load_sessions(nullptr).size(), 2u);
  EXPECT_TRUE(b->load_session("s-a"));
}

/// An office-like grid: a wall across the middle with a door in it.
geometry::Map grid_map() {
  geometry::OccupancyGrid g;
  g.width = 400;
  g.height = 300;
  g.resolution_m = 0.05;
  g.origin = {-1.0, -2.0, 0.25};
  g.cells.assign(std::size_t{g.width} * g.height, 0);
  for (std::uint32_t y = 0; y < g.height; ++y) {
    if (y < 140 || y > 160) g.cells[g.index(200, y)] = 100;
  }
  g.cells[0] = geometry::OccupancyGrid::kUnknown;
  geometry::Map m;
  m.grid = std::make_shared<geometry::DistanceField>(g);
  m.bounds = m.grid->grid().extent();
  m.obstacles = {{{3.0, 4.0}, 0.2}};
  return m;
}

TEST_P(StoreContractTest, AGridIsStoredOnceAndReadBackSharedByEveryRecordOnIt) {
  const geometry::Map m = grid_map();
  SessionRecord a = record("s1"), b = record("s2");
  a.map = b.map = m;
  {
    auto store = backend_->open();
    store->apply({{a}, {}, {{"map-1", "office", "ops", m}, {"map-2", "again", "ops", m}}, {}});
    store->apply({{b}, {}, {}, {}});
  }
  EXPECT_EQ(backend_->value("SELECT COUNT(*) FROM grids"), "1") << "the cells once, not 4 times";
  auto store = backend_->open();  // A restarted server: nothing held yet.
  const std::vector<MapRecord> maps = store->load_maps();
  const std::vector<SessionRecord> sessions = store->load_sessions(nullptr);
  ASSERT_EQ(maps.size(), 2u);
  ASSERT_EQ(sessions.size(), 2u);
  ASSERT_TRUE(maps[0].map.grid);
  EXPECT_EQ(maps[0].map.grid->grid().cells, m.grid->grid().cells);
  EXPECT_EQ(maps[0].map.grid->grid().origin, m.grid->grid().origin);
  EXPECT_EQ(maps[0].map.obstacles.size(), 1u);
  for (const auto* g :
       {maps[1].map.grid.get(), sessions[0].map.grid.get(), sessions[1].map.grid.get()}) {
    EXPECT_EQ(g, maps[0].map.grid.get()) << "one distance field for every record on the grid";
  }
  EXPECT_EQ(session::to_json(sessions[0]), session::to_json(a));
}

TEST_P(StoreContractTest, ASessionWhoseGridIsDamagedIsNeverLoadedWithoutItsWalls) {
  SessionRecord a = record("s1");
  a.map = grid_map();
  backend_->open()->apply({{a, record("s2")}, {}, {{"map-1", "office", "ops", a.map}}, {}});
  // Other cells under the same id: the hash no longer matches.
  backend_->sql("UPDATE grids SET cells = '" + encode_cells(std::vector<std::uint8_t>(120000, 0)) +
                "'");
  auto store = backend_->open();
  std::vector<std::string> unreadable;
  const std::vector<SessionRecord> all = store->load_sessions(&unreadable);
  ASSERT_EQ(all.size(), 1u);
  EXPECT_EQ(all[0].id, "s2");
  EXPECT_EQ(unreadable, std::vector<std::string>{"s1"});
  EXPECT_THROW(store->load_session("s1"), StoreError);
  EXPECT_THROW(store->load_maps(), StoreError);
  backend_->sql("DELETE FROM grids");
  EXPECT_THROW(store->load_session("s1"), StoreError) << "and none at all";
}

TEST_P(StoreContractTest, AGridNoRecordNamesIsKeptForAnHourThenForgotten) {
  auto store = backend_->open();
  SessionRecord a = record("s1");
  a.map = grid_map();
  store->apply({{a}, {}, {}, {}});
  store->apply({{}, {"s1"}, {}, {}});
  EXPECT_EQ(backend_->value("SELECT COUNT(*) FROM grids"), "1") << "named an instant ago";
  backend_->sql("UPDATE grids SET touched_unix_s = touched_unix_s - 3700");
  store->apply({{record("s2")}, {}, {}, {}});
  EXPECT_EQ(backend_->value("SELECT COUNT(*) FROM grids"), "1") << "only removals forget";
  store->apply({{}, {"s2"}, {}, {}});
  EXPECT_EQ(backend_->value("SELECT COUNT(*) FROM grids"), "0");
}

TEST_P(StoreContractTest, ALeaseIsOneReplicasUntilItExpiresOrIsReleased) {
  auto a = backend_->open();
  auto b = backend_->open();  // Another replica's connection.
  EXPECT_EQ(a->lease_holder("s1"), "");
  EXPECT_TRUE(a->acquire_lease("s1", "replica-a", 5.0));
  EXPECT_TRUE(a->acquire_lease("s1", "replica-a", 5.0)) << "renewed";
  EXPECT_FALSE(b->acquire_lease("s1", "replica-b", 5.0));
  EXPECT_EQ(b->lease_holder("s1"), "replica-a");
  // What a refused stream is told to wait (x-conav-retry-after-ms): the time left, on the
  // store's clock.
  const SessionStore::LeaseView held = b->lease_of("s1");
  EXPECT_EQ(held.replica, "replica-a");
  EXPECT_GT(held.left_s, 4.0);
  EXPECT_LE(held.left_s, 5.0);
  EXPECT_EQ(b->lease_of("s-none").replica, "");
  b->release_lease("s1", "replica-b");  // Not b's to give up.
  EXPECT_FALSE(b->acquire_lease("s1", "replica-b", 5.0));
  a->release_lease("s1", "replica-a");
  EXPECT_TRUE(b->acquire_lease("s1", "replica-b", 0.2));
  EXPECT_FALSE(a->acquire_lease("s1", "replica-a", 5.0));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  EXPECT_EQ(a->lease_holder("s1"), "") << "expired";
  EXPECT_TRUE(a->acquire_lease("s1", "replica-a", 5.0)) << "taken once expired";
  EXPECT_TRUE(b->acquire_lease("s2", "replica-b", 5.0)) << "leases are per session";
}

TEST_P(StoreContractTest, LeasesAreRenewedTogetherOnlyWhileTheyAreTheReplicas) {
  auto a = backend_->open();
  auto b = backend_->open();
  ASSERT_TRUE(a->acquire_lease("s1", "replica-a", 0.3));
  ASSERT_TRUE(a->acquire_lease("s2", "replica-a", 0.3));
  ASSERT_TRUE(b->acquire_lease("s3", "replica-b", 5.0));
  SessionStore::Renewal r =
      a->renew_leases({"s1", "s2", "s3", "s-none", "quote\"d"}, "replica-a", 5.0);
  std::sort(r.renewed.begin(), r.renewed.end());
  EXPECT_EQ(r.renewed, (std::vector<std::string>{"s1", "s2"})) << "not b's, not a missing one";
  EXPECT_TRUE(r.wanted.empty());
  std::this_thread::sleep_for(std::chrono::milliseconds(400));
  EXPECT_EQ(b->lease_holder("s1"), "replica-a") << "renewed past its first 0.3 s";
  EXPECT_FALSE(b->acquire_lease("s1", "replica-b", 5.0));
  const SessionStore::Renewal none = a->renew_leases({}, "replica-a", 5.0);
  EXPECT_TRUE(none.renewed.empty());
  EXPECT_TRUE(none.wanted.empty());
}

TEST_P(StoreContractTest, ARefusedReplicaAsksTheHolderWhoseRenewalsSayItIsWanted) {
  auto a = backend_->open();
  auto b = backend_->open();
  ASSERT_TRUE(a->acquire_lease("s1", "replica-a", 5.0));
  ASSERT_TRUE(a->acquire_lease("s2", "replica-a", 5.0));
  ASSERT_FALSE(b->acquire_lease("s1", "replica-b", 5.0));
  // What a refused stream is told to wait (x-conav-retry-after-ms), on the store's clock.
  const SessionStore::LeaseView asked = b->ask_for_lease("s1", "replica-b");
  EXPECT_EQ(asked.replica, "replica-a");
  EXPECT_GT(asked.left_s, 4.0);
  EXPECT_LE(asked.left_s, 5.0);
  EXPECT_EQ(b->ask_for_lease("s-none", "replica-b").replica, "") << "nobody's to ask";
  EXPECT_EQ(a->ask_for_lease("s2", "replica-a").replica, "") << "not of itself";
  SessionStore::Renewal r = a->renew_leases({"s1", "s2"}, "replica-a", 5.0);
  std::sort(r.renewed.begin(), r.renewed.end());
  EXPECT_EQ(r.renewed, (std::vector<std::string>{"s1", "s2"}));
  EXPECT_EQ(r.wanted, std::vector<std::string>{"s1"});
  EXPECT_TRUE(a->acquire_lease("s1", "replica-a", 5.0)) << "its own, renewed";
  EXPECT_EQ(a->renew_leases({"s1"}, "replica-a", 5.0).wanted, std::vector<std::string>{"s1"})
      << "still asked for";
  // A want older than two leases is forgotten: the one who asked has gone elsewhere.
  backend_->sql("UPDATE leases SET wanted_unix_s = wanted_unix_s - 11");
  EXPECT_TRUE(a->renew_leases({"s1"}, "replica-a", 5.0).wanted.empty());
  // Asked again, handed over: the new holder is not asked for it by what was asked of a.
  b->ask_for_lease("s1", "replica-b");
  a->release_lease("s1", "replica-a");
  ASSERT_TRUE(b->acquire_lease("s1", "replica-b", 5.0));
  EXPECT_TRUE(b->renew_leases({"s1"}, "replica-b", 5.0).wanted.empty());
  // And taken over once run out (not released): the want is the old holder's too.
  ASSERT_TRUE(a->acquire_lease("s3", "replica-a", 0.2));
  b->ask_for_lease("s3", "replica-b");
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  ASSERT_TRUE(b->acquire_lease("s3", "replica-b", 5.0));
  EXPECT_TRUE(b->renew_leases({"s3"}, "replica-b", 5.0).wanted.empty());
}

TEST_P(StoreContractTest, RemovingASessionRemovesItsLease) {
  auto store = backend_->open();
  store->apply({{record("s1")}, {}, {}, {}});
  ASSERT_TRUE(store->acquire_lease("s1", "replica-a", 60.0));
  store->apply({{}, {"s1"}, {}, {}});
  EXPECT_EQ(store->lease_holder("s1"), "");
}

TEST_P(StoreContractTest, OnlyPostgresIsShared) {
  EXPECT_EQ(backend_->open()->shared(), GetParam() == Kind::kPostgres);
}

INSTANTIATE_TEST_SUITE_P(Backends, StoreContractTest,
                         ::testing::Values(Kind::kSqlite, Kind::kPostgres), [](const auto& p) {
                           return p.param == Kind::kSqlite ? "Sqlite" : "Postgres";
                         });

TEST(OpenStoreTest, TheUrlPicksTheBackEndAndBadOnesAreClearErrors) {
  EXPECT_THROW(open_store("mysql://x"), std::invalid_argument);
  EXPECT_THROW(open_store("sqlite://"), std::invalid_argument);
  try {
    open_store("sqlite:///nonexistent-dir-conav/s.db");
    FAIL();
  } catch (const StoreError& e) {
    EXPECT_THAT(e.what(), HasSubstr("/nonexistent-dir-conav/s.db"));
  }
  EXPECT_EQ(redact_url("postgresql://conav:secret@db:5432/conav"),
            "postgresql://conav:***@db:5432/conav");
  EXPECT_EQ(redact_url("postgresql://conav@db:5432/conav"), "postgresql://conav@db:5432/conav");
  try {
    open_store("mysql://user:hunter2@db/x");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), Not(HasSubstr("hunter2"))) << "no password in an error";
  }
}

TEST(OpenStoreTest, APostgresServerThatIsNotThereIsAnErrorNotAHang) {
  // Port 9 on loopback: nothing listens (discard is not run here); refused at once.
  const auto started = std::chrono::steady_clock::now();
  try {
    open_store("postgresql://conav:pw@127.0.0.1:9/conav");
    FAIL();
  } catch (const StoreError& e) {
    EXPECT_THAT(e.what(), HasSubstr("127.0.0.1"));
    EXPECT_THAT(e.what(), Not(HasSubstr(":pw@")));
  }
  EXPECT_LT(std::chrono::steady_clock::now() - started, std::chrono::seconds(10));
}

TEST(PostgresStoreTest, ARestartedDatabaseIsReconnectedOnTheNextCall) {
  CONAV_REQUIRE(testing::have_postgres_server(), "a PostgreSQL server (postgresql-15)");
  PostgresBackend backend;
  auto store = backend.open();
  store->apply({{record("s1")}, {}, {}, {}});
  PostgresBackend::server().stop();
  EXPECT_THROW(store->apply({{record("s2")}, {}, {}, {}}), StoreError);
  PostgresBackend::server().start();
  store->apply({{record("s2")}, {}, {}, {}});  // A new connection, no new store.
  EXPECT_EQ(store->load_sessions(nullptr).size(), 2u);
}

// Breaking it looks like: a replica back from a stop (SIGSTOP, a hung link), whose writer
// runs before its lease keeper finds the lease gone, writes its old copy over the record of
// the replica that took the session meanwhile: the robot's pose and path go back in time.
TEST(PostgresStoreTest, AStaleReplicaWritesNothingOverTheRecordOfTheOneThatTookItsSession) {
  CONAV_REQUIRE(testing::have_postgres_server(), "a PostgreSQL server (postgresql-15)");
  PostgresBackend backend;
  auto a = backend.open();
  auto b = backend.open();  // Another replica's connection.
  const auto written_by = [](SessionRecord r, const std::string& replica) {
    r.written_by = replica;
    return r;
  };
  a->apply({{written_by(record("s1", 1.0), "replica-a")}, {}, {}, {}});  // Made at a.
  ASSERT_TRUE(b->acquire_lease("s1", "replica-b", 0.2));
  b->apply({{written_by(record("s1", 2.0), "replica-b")}, {}, {}, {}});
  const SessionRecord stale = written_by(record("s1", 3.0), "replica-a");
  a->apply({{stale, written_by(record("s2", 4.0), "replica-a")}, {}, {}, {}});
  EXPECT_EQ(a->load_session("s1")->robot_pose.x, 2.0) << "b's record stands";
  EXPECT_EQ(a->load_session("s2")->robot_pose.x, 4.0) << "the rest of the batch went in";
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  ASSERT_EQ(a->lease_holder("s1"), "") << "b's lease ran out";
  a->apply({{stale}, {}, {}, {}});
  EXPECT_EQ(a->load_session("s1")->robot_pose.x, 2.0) << "its row stands until it is taken";
  ASSERT_TRUE(a->acquire_lease("s1", "replica-a", 5.0));
  a->apply({{stale}, {}, {}, {}});
  EXPECT_EQ(a->load_session("s1")->robot_pose.x, 3.0) << "the holder's writes count";
}

}  // namespace
}  // namespace conav::store
