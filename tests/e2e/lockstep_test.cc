// Lockstep across processes: sleighd in synchronous mode with two external controller processes
// (the example controller, --lockstep). Two runs of one scripted scenario give byte-identical
// state sequences; the torque over every tick is exactly the controller's answer to the state
// before it; a controller killed with SIGKILL is dropped after its lease and the fleet steps on,
// also one gone before its first answer; a lockstep world ticks only on step requests.
#include <gtest/gtest.h>

#include <signal.h>

#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <thread>

#include "e2e_support.h"

namespace sleigh::testing {
namespace {

using namespace std::chrono_literals;

constexpr int kLastSeq = 300;  // ticks per run: 3 s of simulated time

// Two viscous sleighs with different goals and starts, paused until both controllers registered.
constexpr const char* kScenario = R"({"name": "e2e", "time_mode": "synchronous", "paused": true,
  "fleet": [{"id": "a", "model": "viscous"},
            {"id": "b", "model": "viscous", "params": {"c": 1}, "init": {"u": 0.1}}]})";

std::string Slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::vector<std::string> Fields(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> out;
  for (std::string f; in >> f;) out.push_back(f);
  return out;
}

std::vector<std::string> Controller(const std::string& id, const std::string& goal,
                                    const std::string& record) {
  return {Bin("sleigh-speed-controller"),
          "--domain",
          std::to_string(TestDomain()),
          "--id",
          id,
          "--goal",
          goal,
          "--lockstep",
          "--record",
          record,
          "--until-seq",
          std::to_string(kLastSeq),
          "--report",
          "0"};
}

// Waits for `n` events of `kind`; true when they came.
bool WaitEvents(client::EventStream& events, client::EventKind kind, int n,
                std::chrono::milliseconds limit) {
  int seen = 0;
  while (seen < n && NextWhere<client::Event>(
                         events, [&](const client::Event& e) { return e.kind == kind; }, limit))
    ++seen;
  return seen == n;
}

// One run of the scenario: what each controller recorded, one line per state it answered.
std::map<std::string, std::string> RunScenario() {
  Sleighd server(kScenario);
  client::Client client(TestClientOptions());
  auto events = client.SubscribeEvents();
  TempFile record_a(""), record_b("");
  Process a(Controller("a", "speed:v=0.2", record_a.path()));
  Process b(Controller("b", "speed:v=0.1,heading=1", record_b.path()));
  EXPECT_TRUE(WaitEvents(*events, client::EventKind::kControllerRegistered, 2, 10s))
      << a.err() << b.err();
  client.Resume();
  EXPECT_EQ(a.Wait(60s), 0) << a.err();
  EXPECT_EQ(b.Wait(60s), 0) << b.err();
  return {{"a", Slurp(record_a.path())}, {"b", Slurp(record_b.path())}};
}

TEST(Lockstep, TwoRunsWithTwoExternalControllersAreBitIdentical) {
  const auto first = RunScenario();
  const auto second = RunScenario();
  for (const char* id : {"a", "b"}) {
    const std::vector<std::string> lines = Lines(first.at(id));
    // Every state from 0 to the last was answered once, in order: no tick ran without an answer.
    ASSERT_EQ(lines.size(), static_cast<size_t>(kLastSeq + 1)) << id;
    for (size_t k = 0; k < lines.size(); ++k) {
      const auto f = Fields(lines[k]);
      ASSERT_EQ(f.at(0), std::to_string(k)) << id;
      // The torque acting over tick k (published with state k) is the answer to state k - 1.
      if (k > 0) {
        EXPECT_EQ(f.at(f.size() - 4), Fields(lines[k - 1]).back()) << id << " tick " << k;
      }
    }
    EXPECT_NE(Fields(lines.back()).back(), Fields(lines[1]).back()) << id << ": the law did steer";
    // Byte for byte (hexadecimal floats): the same states, the same torques.
    EXPECT_EQ(first.at(id), second.at(id)) << id;
  }
  EXPECT_NE(first.at("a"), first.at("b"));
}

TEST(Lockstep, AKilledControllerIsDroppedAfterItsLeaseAndTheFleetStepsOn) {
  constexpr double kLease = 0.5;  // [s] b's torque writer
  // A long lockstep_timeout: the drop must come from the lease, not from the backstop.
  Sleighd server(R"({"name": "e2e", "time_mode": "synchronous", "lockstep_timeout": 30,
    "fleet": [{"id": "a", "model": "viscous"}, {"id": "b", "model": "viscous"}]})");
  client::Client client(TestClientOptions());
  auto events = client.SubscribeEvents();
  auto states = client.SubscribeState("a");
  // a, which must survive, gets a 3 s lease: on a loaded machine a 0.5 s lease lapsed for it too.
  Process a({Bin("sleigh-speed-controller"), "--domain", std::to_string(TestDomain()), "--id", "a",
             "--lockstep", "--report", "0", "--lease", "3"});
  Process b({Bin("sleigh-speed-controller"), "--domain", std::to_string(TestDomain()), "--id", "b",
             "--lockstep", "--report", "0", "--lease", "0.5"});
  // b is killed in mid-run: after 1 s of ticks that each waited for its answer. (Counting a's
  // states is not enough: the controller that registers first drives the world alone until the
  // other joins, hundreds of ticks on a loaded machine, and b was then often killed before its
  // first answer; that case is the next test.)
  std::map<std::string, double> joined;  // id -> simulated time of its registration [s]
  while (joined.size() < 2 && NextWhere<client::Event>(
                                  *events,
                                  [&](const client::Event& e) {
                                    if (e.kind == client::EventKind::kControllerRegistered)
                                      joined[e.id] = e.sim_time;
                                    return e.kind == client::EventKind::kControllerRegistered;
                                  },
                                  10s)) {
  }
  ASSERT_EQ(joined.size(), 2u) << a.err() << b.err();
  uint64_t seq_at_kill = 0;
  ASSERT_TRUE(NextWhere<client::State>(
      *states,
      [&](const client::State& s) {
        seq_at_kill = s.seq;
        return s.t >= joined.at("b") + 1.0;
      },
      20s))
      << b.err();

  b.Signal(SIGKILL);
  const auto killed = std::chrono::steady_clock::now();
  ASSERT_EQ(b.Wait(5s), 128 + SIGKILL);
  // What ran before b's last answer: the states still on their way. The world then waits a lease
  // (0.5 s) for b, so a pause of 0.2 s ends the pre-kill states (50 ms was too short on a
  // loaded machine: states delayed by more arrived after it and looked like a world running on).
  while (auto s = states->Next(200ms)) seq_at_kill = s->seq;
  const auto dropped = NextWhere<client::Event>(
      *events,
      [](const client::Event& e) { return e.kind == client::EventKind::kControllerDropped; }, 5s);
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - killed).count();
  ASSERT_TRUE(dropped);
  EXPECT_EQ(dropped->id, "b");
  // When its torque writer's lease lapses (Cyclone checks leases on its own thread; measured
  // 0.50 s in 16 of 16 runs), plus slack for a loaded 2-core machine.
  EXPECT_GE(elapsed, kLease - 0.1) << dropped->text;
  EXPECT_LT(elapsed, kLease + 1.0) << dropped->text;
  EXPECT_NE(dropped->text.find("liveliness lapsed"), std::string::npos) << dropped->text;
  // The barrier held while b's lease ran out: the world waited for b, it did not run ahead...
  std::optional<client::State> next = states->Next(2s);
  ASSERT_TRUE(next);
  EXPECT_LE(next->seq, seq_at_kill + 2);
  // ...and steps on without it: a (alive, asserting liveliness while it waited) is still driving.
  EXPECT_TRUE(NextWhere<client::State>(
      *states, [&](const client::State& s) { return s.seq >= seq_at_kill + 200; }, 20s));
  EXPECT_TRUE(a.running()) << a.err();
  // ServerInfo comes once a second: the first one after the drop counts one controller.
  std::optional<client::ServerInfo> info;
  const auto give_up = std::chrono::steady_clock::now() + 3s;
  do info = client.Server(1s);
  while (info && info->controllers != 1 && std::chrono::steady_clock::now() < give_up);
  ASSERT_TRUE(info);
  EXPECT_EQ(info->time_mode, client::TimeMode::kSynchronous);
  EXPECT_EQ(info->controllers, 1u);
}

// A controller gone between its registration and its first answer. Its torque writer wrote
// nothing, so no instance names it; it lapses one lease after the server discovered it, and the
// server ties it to the registration by their participant. Here the test itself is that
// controller: to the server, a writer that neither writes nor asserts looks exactly like one
// whose process was killed in that window (in the failing runs of the test above, 1 ms after
// registering), and here its lapse comes at a time the test knows. Before, nothing named the
// lapsed writer's instance and the barrier waited for b until lockstep_timeout (30 s).
TEST(Lockstep, AControllerGoneBeforeItsFirstAnswerIsDroppedAfterItsLease) {
  constexpr double kLease = 2.0;  // [s] the silent writer's: its registration arrives well before
  Sleighd server(R"({"name": "e2e", "time_mode": "synchronous", "lockstep_timeout": 30,
    "fleet": [{"id": "a", "model": "viscous"}, {"id": "b", "model": "viscous"}]})");
  client::Client client(TestClientOptions());
  auto events = client.SubscribeEvents();
  auto states = client.SubscribeState("a");
  Process a({Bin("sleigh-speed-controller"), "--domain", std::to_string(TestDomain()), "--id", "a",
             "--lockstep", "--report", "0", "--lease", "3"});
  ASSERT_TRUE(WaitEvents(*events, client::EventKind::kControllerRegistered, 1, 10s)) << a.err();
  ASSERT_TRUE(NextWhere<client::State>(
      *states, [](const client::State& s) { return s.seq >= 10; }, 10s))
      << a.err();

  const auto created = std::chrono::steady_clock::now();  // the server discovers the writer later
  auto silent = client.MakeTorqueWriter("b", kLease);
  client.RegisterController("b");
  const auto registered = std::chrono::steady_clock::now();
  std::optional<client::Event> joined, dropped;
  NextWhere<client::Event>(
      *events,
      [&](const client::Event& e) {
        if (e.kind == client::EventKind::kControllerRegistered && e.id == "b") joined = e;
        if (e.kind == client::EventKind::kControllerDropped) dropped = e;
        return dropped.has_value();
      },
      10s);
  const auto now = std::chrono::steady_clock::now();
  ASSERT_TRUE(joined);
  ASSERT_TRUE(dropped);
  EXPECT_EQ(dropped->id, "b");
  EXPECT_NE(dropped->text.find("liveliness lapsed"), std::string::npos) << dropped->text;
  EXPECT_GE(std::chrono::duration<double>(now - created).count(), kLease) << dropped->text;
  EXPECT_LT(std::chrono::duration<double>(now - registered).count(), kLease + 1.0) << dropped->text;
  // The world held for b from its registration to its drop (not one tick between: events carry
  // the simulated time), then steps on without it.
  EXPECT_EQ(dropped->sim_time, joined->sim_time);
  EXPECT_TRUE(NextWhere<client::State>(
      *states, [&](const client::State& s) { return s.t >= dropped->sim_time + 2.0; }, 20s))
      << a.err();
  EXPECT_TRUE(a.running()) << a.err();
}

TEST(Lockstep, ALockstepWorldTicksOnlyOnStepRequests) {
  Sleighd server(R"({"name": "e2e", "fleet": [{"id": "a", "model": "viscous"}]})");
  ASSERT_EQ(Ctl({"rate", "--lockstep"}).status, 0);
  std::this_thread::sleep_for(300ms);
  const RunResult step = Ctl({"step", "25"});
  ASSERT_EQ(step.status, 0) << step.err;
  const uint64_t reached = std::stoull(step.out);
  std::this_thread::sleep_for(300ms);  // 30 real-time ticks would have run by now
  const RunResult again = Ctl({"step", "1"});
  ASSERT_EQ(again.status, 0) << again.err;
  EXPECT_EQ(std::stoull(again.out), reached + 1);  // nothing ran between the two steps
  ASSERT_EQ(Ctl({"rate", "--realtime"}).status, 0);
  const RunResult refused = Ctl({"step", "1"});
  EXPECT_EQ(refused.status, 10 + static_cast<int>(client::ErrorCode::kBadRequest)) << refused.err;
  EXPECT_NE(refused.err.find("pause first"), std::string::npos) << refused.err;
}

}  // namespace
}  // namespace sleigh::testing
