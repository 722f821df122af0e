// The client library against sleighd's core and DDS adapter on real DDS (loopback, one process):
// requests with typed errors, the catalogue, state streams, torque writers and their fail-safe,
// world control, timeouts.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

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
std::optional<T> NextWhere(Stream<T>& s, std::function<bool(const T&)> ok, std::chrono::milliseconds limit = 3000ms) {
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
  EXPECT_EQ(CodeOf([&] { client_.Kill(std::string(64, 'x')); }), ErrorCode::kInvalidParameter);  // client-side bound
  EXPECT_EQ(client_.List(), (std::vector<std::string>{"v", "c"}));
}

TEST_F(ClientTest, StatesArriveEveryTickInOrder) {
  auto states = client_.SubscribeState("v", 16);
  ASSERT_TRUE(states->Next(3000ms));
  std::vector<State> got;
  while (got.size() < 50)
    if (auto s = states->Next(1000ms)) got.push_back(*s);
    else break;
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
  ASSERT_TRUE(NextWhere<Event>(*events, [](const Event& e) { return e.kind == EventKind::kTorqueWriterLost && e.id == "v"; }));
  EXPECT_TRUE(NextWhere<State>(*states, [](const State& s) { return s.tau == 0.0; }));
}

// Goals on the sleigh/goal topic: no reply; a bad one is an event, a good one changes the mode.
TEST_F(ClientTest, GoalsOnTheTopic) {
  auto events = client_.SubscribeEvents();
  control::SpeedHeadingGoal bad;
  bad.speed = -1.0;
  client_.SendGoal("v", bad);
  const auto rejected = NextWhere<Event>(*events, [](const Event& e) {
    return e.kind == EventKind::kCommandRejected && e.id == "v";
  });
  ASSERT_TRUE(rejected);
  EXPECT_EQ(rejected->code, ErrorCode::kInvalidGoal);
  client_.SendGoal("v", control::PeriodicGoal{{1.0, 2.0}});
  ASSERT_TRUE(NextWhere<Event>(*events, [](const Event& e) { return e.kind == EventKind::kGoalSet && e.id == "v"; }));
  EXPECT_EQ(client_.Info("v", 1000ms)->mode, ControlMode::kPeriodic);
}

TEST_F(ClientTest, PauseStepResume) {
  client_.Pause();
  const uint64_t at = client_.Step(5);
  EXPECT_EQ(client_.Step(3), at + 3);
  auto clock = client_.SubscribeClock();
  client_.Resume();
  ASSERT_TRUE(NextWhere<Clock>(*clock, [&](const Clock& c) { return !c.paused && c.tick > at + 10; }));
}

// Two servers on one domain (not a supported deployment: README): a client without a server
// name pins itself to the one that answered its first request, and every later request goes to
// that one only. Before, every request carried server "" and both servers executed it (a spawn
// made an instance on each).
TEST(TwoServers, AClientTalksToTheServerThatAnsweredFirst) {
  auto config = [](const std::string& name, const std::string& id) {
    server::ServerConfig c;
    c.name = name;
    c.fleet.resize(1);
    c.fleet[0].id = id;
    c.fleet[0].model = "viscous";
    return c;
  };
  sleigh::testing::InProcessServer alpha(config("alpha", "a1"), sleigh::testing::TestDomain());
  sleigh::testing::InProcessServer beta(config("beta", "b1"), sleigh::testing::TestDomain());
  ClientOptions named = Options();
  named.server = "alpha";
  Client to_alpha(named);
  named.server = "beta";
  Client to_beta(named);
  EXPECT_EQ(to_alpha.List(), std::vector<std::string>{"a1"});
  EXPECT_EQ(to_beta.List(), std::vector<std::string>{"b1"});

  Client any(Options());
  EXPECT_EQ(any.server(), "");
  const std::vector<std::string> first = any.List();
  const std::string pinned = any.server();
  ASSERT_TRUE(pinned == "alpha" || pinned == "beta") << pinned;
  EXPECT_EQ(first, std::vector<std::string>{pinned == "alpha" ? "a1" : "b1"});
  SpawnOptions o;
  o.model = "viscous";
  o.id = "x";
  ASSERT_EQ(any.Spawn(o), "x");
  const auto on_alpha = to_alpha.List();
  const auto on_beta = to_beta.List();
  const bool alpha_has = std::count(on_alpha.begin(), on_alpha.end(), "x") == 1;
  const bool beta_has = std::count(on_beta.begin(), on_beta.end(), "x") == 1;
  EXPECT_NE(alpha_has, beta_has);  // exactly one server made it
  EXPECT_EQ(alpha_has, pinned == "alpha");
  for (int i = 0; i < 5; ++i) EXPECT_EQ(any.List(), pinned == "alpha" ? on_alpha : on_beta);
  EXPECT_EQ(any.server(), pinned);
  // What it shows of the catalogue and the server is the pinned server's.
  for (const auto& info : any.Catalogue()) EXPECT_EQ(info.server, pinned) << info.id;
  const auto server_info = any.Server(3000ms);
  ASSERT_TRUE(server_info);
  EXPECT_EQ(server_info->name, pinned);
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
