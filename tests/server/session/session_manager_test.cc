#include "server/session/session_manager.h"

#include <chrono>
#include <thread>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "server/core/planning/plan_tree.h"
#include "server/session/service_error.h"

namespace conav::session {
namespace {

using ::testing::HasSubstr;

ServerParams small() {
  planning::silence_planner_info_logs();
  ServerParams p;
  p.planner.max_nodes = 300;
  p.max_tree_nodes = 1000;
  return p;
}

SessionRequest request(const ServerParams& p) {
  const geometry::Scenario s = geometry::builtin_scenario("default");
  return {"default", s.start, s.goal, p.planner, p.guidance};
}

ErrorCode code_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const ServiceError& e) {
    return e.code();
  }
  ADD_FAILURE() << "no error";
  return ErrorCode::kUnavailable;
}

TEST(SessionManagerTest, TheRequestsParametersAreTheSessionsAndAreChecked) {
  const ServerParams p = small();
  SteadyClock clock;
  SessionManager m(p, clock);
  SessionRequest r = request(p);
  r.planner.max_nodes = p.max_tree_nodes + 1;
  EXPECT_EQ(code_of([&] { m.create(r); }), ErrorCode::kInvalidArgument);
  r = request(p);
  r.guidance.k_f = -1.0;
  EXPECT_EQ(code_of([&] { m.create(r); }), ErrorCode::kInvalidArgument);
  r = request(p);
  r.guidance.mode = guidance::GuidanceMode::kDirect;
  EXPECT_EQ(code_of([&] { m.create(r); }), ErrorCode::kInvalidArgument);
  r = request(p);
  r.map_id = "nowhere";
  EXPECT_EQ(code_of([&] { m.create(r); }), ErrorCode::kNotFound);
  r = request(p);
  const SessionManager::Created c = m.create(r);
  EXPECT_EQ(c.session->info().state, SessionState::kPlanning);
  EXPECT_EQ(m.authorize({c.id, c.token, ""}, Need::kDrive), c.session);
  EXPECT_EQ(code_of([&] {
              m.authorize({c.id, c.token + "0", ""}, Need::kWatch);
            }),
            ErrorCode::kUnauthenticated);
}

TEST(SessionManagerTest, IdsAndTokensAreLongRandomAndIndependent) {
  const ServerParams p = small();
  SteadyClock clock;
  SessionManager m(p, clock);
  const auto a = m.create(request(p));
  const auto b = m.create(request(p));
  EXPECT_EQ(a.token.size(), 2 * kTokenBytes);  // 256 bits.
  EXPECT_EQ(a.watch_token.size(), 2 * kTokenBytes);
  EXPECT_EQ(a.id.size(), 1 + 2 * kSessionIdBytes);
  EXPECT_NE(a.token, b.token);
  EXPECT_NE(a.token, a.watch_token);
  EXPECT_NE(a.id, b.id);
  EXPECT_EQ(a.token.find(a.id.substr(1)), std::string::npos);
}

TEST(SessionManagerTest, EachCredentialAllowsWhatItShouldAndNoMore) {
  const ServerParams p = small();
  SteadyClock clock;
  const ApiKeys keys = ApiKeys::parse(
      "# name role key\nroot admin aaaaaaaaaaaaaaaaaaaa\nann operator bbbbbbbbbbbbbbbbbbbb\n"
      "bob operator cccccccccccccccccccc\n",
      "keys");
  SessionManager m(p, clock, keys);
  EXPECT_EQ(code_of([&] { m.caller(""); }), ErrorCode::kUnauthenticated);
  EXPECT_EQ(code_of([&] { m.caller("dddddddddddddddddddd"); }), ErrorCode::kUnauthenticated);
  const Caller ann = m.caller("bbbbbbbbbbbbbbbbbbbb");
  EXPECT_EQ(ann.name, "ann");
  const auto s = m.create(request(p), ann);
  const auto other = m.create(request(p), m.caller("cccccccccccccccccccc"));
  using E = ErrorCode;
  const auto as = [&](const std::string& token, const std::string& key, Need need) {
    return [&, token, key, need] { m.authorize({s.id, token, key}, need); };
  };
  // Tokens.
  EXPECT_NO_THROW(as(s.token, "", Need::kDrive)());
  EXPECT_NO_THROW(as(s.watch_token, "", Need::kWatch)());
  EXPECT_EQ(code_of(as(s.watch_token, "", Need::kDrive)), E::kPermissionDenied);
  EXPECT_EQ(code_of(as(s.watch_token, "", Need::kClose)), E::kPermissionDenied);
  EXPECT_EQ(code_of(as(other.token, "", Need::kWatch)), E::kUnauthenticated);
  EXPECT_EQ(code_of(as("", "", Need::kWatch)), E::kUnauthenticated);
  // API keys: the owner and admins observe and close, nobody drives, others are refused.
  EXPECT_NO_THROW(as("", "bbbbbbbbbbbbbbbbbbbb", Need::kClose)());
  EXPECT_NO_THROW(as("", "aaaaaaaaaaaaaaaaaaaa", Need::kWatch)());
  EXPECT_EQ(code_of(as("", "aaaaaaaaaaaaaaaaaaaa", Need::kDrive)), E::kPermissionDenied);
  EXPECT_EQ(code_of(as("", "cccccccccccccccccccc", Need::kWatch)), E::kPermissionDenied);
  EXPECT_EQ(code_of(as("", "nope-nope-nope-nope", Need::kWatch)), E::kUnauthenticated);
  EXPECT_EQ(code_of([&] { m.authorize({"", s.token, ""}, Need::kWatch); }), E::kInvalidArgument);
  // Listing: an operator sees its own, an admin all.
  EXPECT_EQ(m.list(ann).size(), 1u);
  EXPECT_EQ(m.list(m.caller("aaaaaaaaaaaaaaaaaaaa")).size(), 2u);
  // An operator cannot use another's map, nor delete a built-in.
  geometry::Map map = geometry::builtin_scenario("default").map;
  const std::string mine = m.maps().upload(map, "mine", ann);
  const Caller bob = m.caller("cccccccccccccccccccc");
  SessionRequest on_mine = request(p);
  on_mine.map_id = mine;
  EXPECT_EQ(code_of([&] { m.create(on_mine, bob); }), E::kPermissionDenied);
  EXPECT_NO_THROW(m.create(on_mine, ann));
  EXPECT_EQ(code_of([&] { m.maps().remove(mine, bob); }), E::kPermissionDenied);
  EXPECT_EQ(code_of([&] { m.maps().remove("default", ann); }), E::kFailedPrecondition);
  m.maps().remove(mine, ann);
  EXPECT_EQ(code_of([&] { m.maps().get(mine, ann); }), E::kNotFound);
}

TEST(ApiKeysTest, MalformedFilesAreRefusedWithTheLine) {
  const auto error = [](const std::string& text) {
    try {
      ApiKeys::parse(text, "keys");
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  EXPECT_THAT(error("a admin\n"), HasSubstr("keys:1: expected NAME ROLE KEY"));
  EXPECT_THAT(error("\na root aaaaaaaaaaaaaaaaaaaa\n"), HasSubstr("keys:2: role must be"));
  EXPECT_THAT(error("a admin short\n"), HasSubstr("shorter than 16"));
  EXPECT_THAT(error("a admin aaaaaaaaaaaaaaaaaaaa\na operator bbbbbbbbbbbbbbbbbbbb\n"),
              HasSubstr("given twice"));
  EXPECT_THAT(error("# nothing\n"), HasSubstr("no keys"));
  const ApiKeys k = ApiKeys::parse("a admin aaaaaaaaaaaaaaaaaaaa # the admin\n", "keys");
  EXPECT_TRUE(k.enabled());
  ASSERT_TRUE(k.find("aaaaaaaaaaaaaaaaaaaa"));
  EXPECT_EQ(k.find("aaaaaaaaaaaaaaaaaaaa")->role, Role::kAdmin);
  EXPECT_FALSE(k.find("aaaaaaaaaaaaaaaaaaab"));
}

TEST(MapStoreTest, PagesCoverEveryMapOnceAndStayUnderTheMessageLimit) {
  MapStore store(1000);
  const Caller who{"ann", Role::kOperator};
  geometry::Map big;
  big.bounds = {0, 0, 1000, 1000};
  for (int i = 0; i < 10'000; ++i) {
    big.obstacles.push_back({{5.0 + (i % 100) * 9.0, 5.0 + (i / 100) * 9.0}, 1.0});
  }
  for (int i = 0; i < 16; ++i) store.upload(big, "big", who);
  std::size_t seen = 0, pages = 0;
  std::string token;
  do {
    const MapStore::Page page = store.list(who, 0, token);
    std::size_t obstacles = 0;
    for (const auto& e : page.maps) obstacles += e.map.obstacles.size();
    EXPECT_LE(64 + 30 * obstacles, MapStore::kMaxPageBytes + 30 * 10'000);
    EXPECT_LE(obstacles * 30, 4u << 20) << "a page a default client could not read";
    seen += page.maps.size();
    token = page.next_page_token;
    ++pages;
  } while (!token.empty());
  EXPECT_EQ(seen, 16u + 2u);  // And the two built-ins.
  EXPECT_GT(pages, 1u);
  EXPECT_EQ(store.list(who, 1, "").maps.size(), 1u);
  EXPECT_THROW(store.list(who, 0, "garbage"), ServiceError);
  MapStore small_store(2);
  store.upload(big, "one", {"bob", Role::kOperator});  // Another key's.
  small_store.upload(big, "one", who);
  small_store.upload(big, "two", who);
  try {
    small_store.upload(big, "three", who);
    FAIL() << "a third map past a limit of two";
  } catch (const ServiceError& e) {
    EXPECT_EQ(e.code(), ErrorCode::kResourceExhausted);
  }
  // bob's map is not ann's to see: over every page, her 16 and the two built-ins, still.
  std::size_t ann_sees = 0;
  token.clear();
  do {
    const MapStore::Page page = store.list(who, 0, token);
    ann_sees += page.maps.size();
    token = page.next_page_token;
  } while (!token.empty());
  EXPECT_EQ(ann_sees, 18u);
}

TEST(SessionManagerTest, TheServersOwnTreeSizeMustFitItsLimit) {
  ServerParams p = small();
  p.planner.max_nodes = p.max_tree_nodes + 1;
  EXPECT_THROW(validate(p), std::invalid_argument);
}

}  // namespace
}  // namespace conav::session
