// Commands from other processes: a torque from sleighctl changes that instance and no other;
// bad commands get typed errors (exit codes, events) and leave the fleet as it was.
#include <gtest/gtest.h>

#include <cmath>
#include <thread>

#include "e2e_support.h"

namespace sleigh::testing {
namespace {

using namespace std::chrono_literals;

const char* kConfig = R"({"name": "e2e", "fleet": [
  {"id": "a", "model": "viscous"}, {"id": "b", "model": "viscous"}, {"id": "c", "model": "chaplygin", "init": {"u": 0.5}}]})";

// A rejected request: the exit code of its error, and one line on stderr naming the code.
void ExpectRejected(const std::vector<std::string>& args, int status, const std::string& code) {
  const RunResult r = Ctl(args);
  EXPECT_EQ(r.status, status) << r.err;
  EXPECT_EQ(r.out, "");
  const auto lines = Lines(r.err);
  ASSERT_EQ(lines.size(), 1u) << r.err;
  EXPECT_EQ(lines[0].rfind("sleighctl: error: " + code + ": ", 0), 0u) << lines[0];
}

TEST(Commands, TorqueFromAnotherProcessChangesOnlyThatInstance) {
  Sleighd server(kConfig);
  client::Client client(TestClientOptions());
  auto states = client.SubscribeState("", 64);
  ASSERT_EQ(Ctl({"torque", "a", "0.5"}).status, 0);
  ASSERT_TRUE(NextWhere<client::State>(
      *states, [](const client::State& s) { return s.id == "a" && s.tau == 0.5; }));
  // One second later: a turns and moves; b, identical but untouched, is still exactly at rest.
  std::this_thread::sleep_for(1s);
  while (states->Next(0ms)) {
  }
  const auto a =
      NextWhere<client::State>(*states, [](const client::State& s) { return s.id == "a"; });
  const auto b =
      NextWhere<client::State>(*states, [](const client::State& s) { return s.id == "b"; });
  const auto c =
      NextWhere<client::State>(*states, [](const client::State& s) { return s.id == "c"; });
  ASSERT_TRUE(a && b && c);
  EXPECT_GT(a->x[4], 0.1);  // omega [rad/s]: 0.5 N m on I + m b^2 = 2.5 kg m^2 for ~1 s
  EXPECT_EQ(a->mode, client::ControlMode::kExternal);
  for (double v : b->x) EXPECT_EQ(v, 0.0);
  EXPECT_EQ(b->tau, 0.0);
  EXPECT_EQ(b->mode, client::ControlMode::kNone);
  EXPECT_EQ(c->tau, 0.0);
  EXPECT_EQ(c->mode, client::ControlMode::kNone);
  const auto fleet = client.Catalogue();
  ASSERT_EQ(fleet.size(), 3u);
  EXPECT_EQ(fleet[0].mode, client::ControlMode::kExternal);
  EXPECT_EQ(fleet[1].mode, client::ControlMode::kNone);
  EXPECT_EQ(fleet[2].mode, client::ControlMode::kNone);
}

TEST(Commands, BadCommandsGetTypedErrorsAndChangeNothing) {
  Sleighd server(kConfig);
  client::Client client(TestClientOptions());
  ASSERT_EQ(Ctl({"torque", "a", "0.25"}).status, 0);
  const auto before = client.Catalogue();
  auto events = client.SubscribeEvents();
  auto states = client.SubscribeState("a", 16);

  ExpectRejected({"torque", "a", "nan"}, 16, "INVALID_TORQUE");
  ExpectRejected({"torque", "a", "inf"}, 16, "INVALID_TORQUE");
  ExpectRejected({"torque", "a", "1000"}, 17, "TORQUE_LIMIT");
  ExpectRejected({"torque", "nobody", "1"}, 11, "UNKNOWN_INSTANCE");
  ExpectRejected({"torque", "c", "1"}, 19, "NOT_ACTUATED");
  ExpectRejected({"spawn", "viscous", "--param", "m=-1"}, 14, "INVALID_PARAMETER");
  ExpectRejected({"spawn", "viscous", "--id", "a"}, 12, "DUPLICATE_ID");
  ExpectRejected({"spawn", "hovercraft"}, 13, "UNKNOWN_MODEL");
  ExpectRejected({"spawn", "viscous", "--init", "zeta=1"}, 15, "INVALID_STATE");
  ExpectRejected({"goal", "c", "speed:v=0.2"}, 19, "NOT_ACTUATED");
  ExpectRejected({"kill", "nobody"}, 11, "UNKNOWN_INSTANCE");
  ExpectRejected({"step", "3"}, 20, "BAD_REQUEST");  // the world is running
  ExpectRejected({"--timeout", "1", "--server", "nobody", "list"}, 22, "TIMEOUT");

  // The fleet is as it was, and a still holds its torque.
  const auto after = client.Catalogue();
  ASSERT_EQ(after.size(), before.size());
  for (size_t i = 0; i < after.size(); ++i) {
    EXPECT_EQ(after[i].id, before[i].id);
    EXPECT_EQ(after[i].mode, before[i].mode);
    EXPECT_EQ(after[i].params, before[i].params);
  }
  const auto a = NextWhere<client::State>(*states, [](const client::State&) { return true; });
  ASSERT_TRUE(a);
  EXPECT_EQ(a->tau, 0.25);

  // A NaN on the sleigh/torque topic is rejected the same way, reported as an event.
  auto writer = client.MakeTorqueWriter("b");
  writer->Send(std::nan(""));
  const auto rejected = NextWhere<client::Event>(*events, [](const client::Event& e) {
    return e.kind == client::EventKind::kCommandRejected && e.id == "b";
  });
  ASSERT_TRUE(rejected);
  EXPECT_EQ(rejected->code, client::ErrorCode::kInvalidTorque);
  EXPECT_EQ(client.Info("b", 1s)->mode, client::ControlMode::kNone);
}

// echo follows its instance, not the flow of states: a paused world publishes none and echo
// waits on (it used to exit TIMEOUT after --timeout); when the instance is killed it ends with
// UNKNOWN_INSTANCE.
TEST(Commands, EchoWaitsThroughAPauseAndEndsWhenItsInstanceIsKilled) {
  Sleighd server(kConfig);
  ASSERT_EQ(Ctl({"pause"}).status, 0);
  const RunResult paused = Ctl({"--timeout", "0.5", "echo", "a", "--duration", "2"});
  EXPECT_EQ(paused.status, 0) << paused.err;
  EXPECT_EQ(paused.out, "");  // no tick, no state
  ASSERT_EQ(Ctl({"resume"}).status, 0);

  Process echo(
      {Bin("sleighctl"), "--domain", std::to_string(TestDomain()), "--timeout", "1", "echo", "b"});
  const auto started = std::chrono::steady_clock::now();
  while (Lines(echo.out()).size() < 5 && std::chrono::steady_clock::now() - started < 10s)
    std::this_thread::sleep_for(20ms);
  ASSERT_GE(Lines(echo.out()).size(), 5u) << echo.err();
  ASSERT_EQ(Ctl({"kill", "b"}).status, 0);
  // The catalogue's dispose ends it at once; the List that confirms it is one round trip.
  EXPECT_EQ(echo.Wait(5s), 11) << echo.err();
  const auto lines = Lines(echo.err());
  ASSERT_EQ(lines.size(), 1u) << echo.err();
  EXPECT_EQ(lines[0].rfind("sleighctl: error: UNKNOWN_INSTANCE: ", 0), 0u) << lines[0];
}

// sleighctl watch drops an instance from its table when the catalogue disposes it (it showed a
// killed instance's last state forever).
TEST(Commands, WatchDropsAKilledInstance) {
  Sleighd server(kConfig);
  Process watch({Bin("sleighctl"), "--domain", std::to_string(TestDomain()), "watch", "--period",
                 "0.2", "--duration", "3"});
  // Tables: a header line "ID ..." and one row per instance.
  auto tables = [&] {
    std::vector<std::vector<std::string>> out;
    for (const auto& line : Lines(watch.out())) {
      if (line.rfind("ID ", 0) == 0)
        out.emplace_back();
      else if (!out.empty())
        out.back().push_back(line.substr(0, line.find(' ')));
    }
    return out;
  };
  const auto started = std::chrono::steady_clock::now();
  while (tables().size() < 2 && std::chrono::steady_clock::now() - started < 10s)
    std::this_thread::sleep_for(20ms);
  ASSERT_GE(tables().size(), 2u) << watch.err();
  EXPECT_EQ(tables()[1], (std::vector<std::string>{"a", "b", "c"}));
  ASSERT_EQ(Ctl({"kill", "b"}).status, 0);
  ASSERT_EQ(watch.Wait(10s), 0) << watch.err();
  const auto all = tables();
  ASSERT_GE(all.size(), 4u);
  EXPECT_EQ(all.back(), (std::vector<std::string>{"a", "c"}));
}

// Issue 11, defect 8: a spawn retried under its key (a client that timed out) is spawned once
// and the retry prints the same id; without the key the same spawn is a DUPLICATE_ID.
TEST(Commands, AKeyedRequestRunTwiceIsExecutedOnce) {
  Sleighd server(kConfig);
  const RunResult first = Ctl({"--key", "spawn-k1", "spawn", "viscous", "--id", "k1"});
  ASSERT_EQ(first.status, 0) << first.err;
  EXPECT_EQ(first.out, "k1\n");
  const RunResult again = Ctl({"--key", "spawn-k1", "spawn", "viscous", "--id", "k1"});
  EXPECT_EQ(again.status, 0) << again.err;
  EXPECT_EQ(again.out, "k1\n");
  const RunResult unkeyed = Ctl({"spawn", "viscous", "--id", "k1"});
  EXPECT_NE(unkeyed.status, 0);
  EXPECT_NE(unkeyed.err.find("DUPLICATE_ID"), std::string::npos) << unkeyed.err;
  const RunResult list = Ctl({"list", "--format", "jsonl"});
  ASSERT_EQ(list.status, 0) << list.err;
  EXPECT_EQ(Lines(list.out).size(), 4u) << list.out;  // a, b, c and one k1
}

}  // namespace
}  // namespace sleigh::testing
