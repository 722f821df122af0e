// The client library against sleighd's core and DDS adapter on real DDS (loopback, one process):
// requests with typed errors, the catalogue, state streams, torque writers and their fail-safe,
// world control, timeouts.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <thread>

#include "dds_test_env.h"
#include "in_process_server.h"
#include "sleigh/client/client.h"

namespace sleigh::client {
namespace {

using namespace std::chrono_literals;

server::ServerConfig TwoInstances() {
  server::ServerConfig c;
  c.fleet.resize(2);
  c.fleet[0].id = "v";
  c.fleet[0].model = "viscous";
  c.fleet[1].id = "c";
  c.fleet[1].model = "chaplygin";
  c.fleet[1].init = {{"u", 0.5}};
  return c;
}

ClientOptions Options() {
  ClientOptions o;
  o.domain = sleigh::testing::TestDomain();
  o.timeout = 5000ms;
  return o;
}

template <class T>
std::optional<T> NextWhere(Stream<T>& s, std::function<bool(const T&)> ok,
                           std::chrono::milliseconds limit = 3000ms) {
  const auto end = std::chrono::steady_clock::now() + limit;
  while (std::chrono::steady_clock::now() < end)
    if (auto v = s.Next(100ms); v && ok(*v)) return v;
  return std::nullopt;
}

ErrorCode CodeOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const RequestError& e) {
    return e.code();
  }
  return ErrorCode::kOk;
}

class ClientTest : public ::testing::Test {
 protected:
  sleigh::testing::InProcessServer server_{TwoInstances(), sleigh::testing::TestDomain()};
  Client client_{Options()};
};

TEST_F(ClientTest, SpawnListCatalogueKill) {
  EXPECT_EQ(client_.List(), (std::vector<std::string>{"v", "c"}));
  SpawnOptions o;
  o.model = "viscous";
  o.params = {{"c", 2.0}};
  const std::string id = client_.Spawn(o);
  EXPECT_EQ(id, "viscous-1");
  const std::vector<InstanceInfo> cat = client_.Catalogue();
  ASSERT_EQ(cat.size(), 3u);
  EXPECT_EQ(cat[2].id, "viscous-1");
  EXPECT_EQ(cat[2].params.at("c"), 2.0);
  EXPECT_EQ(cat[2].StateNames(), (std::vector<std::string>{"x", "y", "theta", "u", "omega"}));
  EXPECT_EQ(cat[2].server, "sleighd");

  client_.Kill("v");
  EXPECT_EQ(client_.List(), (std::vector<std::string>{"c", "viscous-1"}));
  // A client that joins now sees the fleet as it is.
  Client late(Options());
  const auto seen = late.Catalogue();
  ASSERT_EQ(seen.size(), 2u);
  EXPECT_EQ(seen[0].id, "c");
  EXPECT_EQ(seen[1].id, "viscous-1");
}

TEST_F(ClientTest, RejectedRequestsCarryTheServersCode) {
  SpawnOptions dup;
  dup.model = "viscous";
  dup.id = "v";
  EXPECT_EQ(CodeOf([&] { client_.Spawn(dup); }), ErrorCode::kDuplicateId);
  SpawnOptions bad;
  bad.model = "viscous";
  bad.params = {{"m", -1.0}};
  try {
    client_.Spawn(bad);
    FAIL();
  } catch (const RequestError& e) {
    EXPECT_EQ(e.code(), ErrorCode::kInvalidParameter);
    EXPECT_EQ(std::string(e.what()), "INVALID_PARAMETER: params.m: must be > 0, got -1");
  }
  EXPECT_EQ(CodeOf([&] { client_.Kill("nobody"); }), ErrorCode::kUnknownInstance);
  EXPECT_EQ(CodeOf([&] { client_.Torque("v", std::nan("")); }), ErrorCode::kInvalidTorque);
  EXPECT_EQ(CodeOf([&] { client_.Torque("c", 1.0); }), ErrorCode::kNotActuated);
  EXPECT_EQ(CodeOf([&] { client_.Step(1); }), ErrorCode::kBadRequest);  // running
  EXPECT_EQ(CodeOf([&] { client_.Kill(std::string(64, 'x')); }),
            ErrorCode::kInvalidParameter);  // client-side bound
  EXPECT_EQ(client_.List(), (std::vector<std::string>{"v", "c"}));
}

TEST_F(ClientTest, StatesArriveEveryTickInOrder) {
  auto states = client_.SubscribeState("v", 16);
  ASSERT_TRUE(states->Next(3000ms));
  std::vector<State> got;
  while (got.size() < 50)
    if (auto s = states->Next(1000ms))
      got.push_back(*s);
    else
      break;
  ASSERT_EQ(got.size(), 50u);
  for (size_t i = 1; i < got.size(); ++i) {
    EXPECT_EQ(got[i].seq, got[i - 1].seq + 1);
    EXPECT_NEAR(got[i].t - got[i - 1].t, 0.01, 1e-9);  // one tick at 100 Hz, rtf 1
    EXPECT_EQ(got[i].id, "v");
  }
  EXPECT_EQ(got[0].x.size(), 5u);
  EXPECT_EQ(got[0].nq, 3u);
}

// Torque from a writer drives the instance; when the writer goes away the server zeroes it.
TEST_F(ClientTest, TorqueWriterAndItsFailSafe) {
  auto events = client_.SubscribeEvents();
  auto states = client_.SubscribeState("v");
  {
    auto writer = client_.MakeTorqueWriter("v", 0.3);
    writer->Send(0.8);
    ASSERT_TRUE(NextWhere<State>(*states, [](const State& s) { return s.tau == 0.8; }));
    const auto info = client_.Info("v", 1000ms);
    ASSERT_TRUE(info);
    EXPECT_EQ(info->mode, ControlMode::kExternal);
  }
  ASSERT_TRUE(NextWhere<Event>(*events, [](const Event& e) {
    return e.kind == EventKind::kTorqueWriterLost && e.id == "v";
  }));
  EXPECT_TRUE(NextWhere<State>(*states, [](const State& s) { return s.tau == 0.0; }));
}

// Goals on the sleigh/goal topic: no reply; a bad one is an event, a good one changes the mode.
TEST_F(ClientTest, GoalsOnTheTopic) {
  auto events = client_.SubscribeEvents();
  control::SpeedHeadingGoal bad;
  bad.speed = -1.0;
  client_.SendGoal("v", bad);
  const auto rejected = NextWhere<Event>(
      *events, [](const Event& e) { return e.kind == EventKind::kCommandRejected && e.id == "v"; });
  ASSERT_TRUE(rejected);
  EXPECT_EQ(rejected->code, ErrorCode::kInvalidGoal);
  client_.SendGoal("v", control::PeriodicGoal{{1.0, 2.0}});
  ASSERT_TRUE(NextWhere<Event>(
      *events, [](const Event& e) { return e.kind == EventKind::kGoalSet && e.id == "v"; }));
  EXPECT_EQ(client_.Info("v", 1000ms)->mode, ControlMode::kPeriodic);
}

// The generic subscription reaches every stream type of the protocol, each with its topic's data.
TEST_F(ClientTest, SubscribeReachesEveryStreamType) {
  auto servers = client_.Subscribe<ServerInfo>();
  const auto info =
      NextWhere<ServerInfo>(*servers, [](const ServerInfo& s) { return s.name == "sleighd"; });
  ASSERT_TRUE(info);
  EXPECT_EQ(info->instances, 2u);
  auto clocks = client_.Subscribe<Clock>();
  EXPECT_TRUE(NextWhere<Clock>(*clocks,
                               [](const Clock& c) { return c.server == "sleighd" && c.tick > 0; }));
  auto entries =
      client_.Subscribe<InstanceInfo>();  // transient-local: the fleet as a late joiner sees it
  EXPECT_TRUE(NextWhere<InstanceInfo>(
      *entries, [](const InstanceInfo& i) { return i.id == "c" && i.model == "chaplygin"; }));
  auto states = client_.Subscribe<State>();
  EXPECT_TRUE(
      NextWhere<State>(*states, [](const State& s) { return s.id == "v" && s.x.size() == 5; }));
  auto events = client_.Subscribe<Event>();
  EXPECT_TRUE(NextWhere<Event>(
      *events, [](const Event& e) { return e.kind == EventKind::kSpawned && e.id == "v"; }));
}

TEST_F(ClientTest, PauseStepResume) {
  client_.Pause();
  const uint64_t at = client_.Step(5);
  EXPECT_EQ(client_.Step(3), at + 3);
  auto clock = client_.SubscribeClock();
  client_.Resume();
  ASSERT_TRUE(
      NextWhere<Clock>(*clock, [&](const Clock& c) { return !c.paused && c.tick > at + 10; }));
}

// Two servers on one domain share one fleet: a client without a server name lists both,
// addresses each instance request to the server that holds the instance, places a spawn on the
// less loaded server, and a named client sees only its server. (The several-process version,
// with a server killed, is tests/e2e/multi_server_test.cc.)
TEST(TwoServers, OneFleetAcrossBoth) {
  auto config = [](const std::string& name, std::vector<std::string> ids) {
    server::ServerConfig c;
    c.name = name;
    for (const auto& id : ids) {
      c.fleet.emplace_back();
      c.fleet.back().id = id;
      c.fleet.back().model = "viscous";
    }
    return c;
  };
  sleigh::testing::InProcessServer alpha(config("alpha", {"a1", "a2"}),
                                         sleigh::testing::TestDomain());
  sleigh::testing::InProcessServer beta(config("beta", {"b1"}), sleigh::testing::TestDomain());
  ClientOptions named = Options();
  named.server = "alpha";
  Client to_alpha(named);
  EXPECT_EQ(to_alpha.List(), (std::vector<std::string>{"a1", "a2"}));

  Client any(Options());
  const auto until = std::chrono::steady_clock::now() + 5s;
  while (any.Servers(1000ms).size() < 2 && std::chrono::steady_clock::now() < until)
    std::this_thread::sleep_for(10ms);
  ASSERT_EQ(any.Servers(0ms).size(), 2u);
  EXPECT_EQ(any.List(), (std::vector<std::string>{"a1", "a2", "b1"}));  // servers by name
  // beta holds fewer instances for the same capacity: the spawn goes there.
  SpawnOptions o;
  o.model = "viscous";
  o.id = "x";
  ASSERT_EQ(any.Spawn(o), "x");
  EXPECT_EQ(any.server(), "beta");
  EXPECT_EQ(CodeOf([&] { any.Spawn(o); }), ErrorCode::kDuplicateId);
  // An instance request goes to its holder: a1 on alpha, although the client spoke to beta last.
  any.Torque("a1", 0.5);
  EXPECT_EQ(any.server(), "alpha");
  std::map<std::string, std::string> where;
  for (const auto& info : any.Catalogue()) where[info.id] = info.server;
  EXPECT_EQ(where, (std::map<std::string, std::string>{
                       {"a1", "alpha"}, {"a2", "alpha"}, {"b1", "beta"}, {"x", "beta"}}));
  // World control needs a name with two servers; nothing is sent without one.
  EXPECT_EQ(CodeOf([&] { any.Pause(); }), ErrorCode::kBadRequest);
  any.Pause("beta");
  EXPECT_GT(any.Step(2, "beta"), 0u);                                        // beta is paused
  EXPECT_EQ(CodeOf([&] { any.Step(2, "alpha"); }), ErrorCode::kBadRequest);  // alpha still runs
  // The named client sees its server only.
  for (const auto& info : to_alpha.Catalogue()) EXPECT_EQ(info.server, "alpha") << info.id;
  ASSERT_EQ(to_alpha.Servers(1000ms).size(), 1u);
}

TEST_F(ClientTest, NoServerOfThatNameTimesOut) {
  ClientOptions o = Options();
  o.server = "nobody";
  o.timeout = 600ms;
  Client lonely(o);
  const auto start = std::chrono::steady_clock::now();
  EXPECT_EQ(CodeOf([&] { lonely.List(); }), ErrorCode::kTimeout);
  EXPECT_LT(std::chrono::steady_clock::now() - start, 2000ms);
}

}  // namespace
}  // namespace sleigh::client
