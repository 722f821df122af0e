// The simulation thread with a real steady clock (short and bounded): commands posted from
// another thread are applied before the next tick, pause stops time, step runs exactly N ticks
// and replies after them, Stop returns promptly.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <mutex>
#include <thread>

#include "fake_transport.h"
#include "sleigh/server/server_loop.h"

namespace sleigh::server {
namespace {

using namespace std::chrono_literals;

// FakeTransport is touched by the loop thread; the test reads it under this lock.
class LockedTransport : public testing::FakeTransport {
 public:
  void PublishClock(const protocol::Clock& c) override {
    std::lock_guard<std::mutex> l(mu);
    last_clock = c;
    ++clock_count;
  }
  void Reply(const RequestOrigin& o, const protocol::Reply& r) override {
    std::lock_guard<std::mutex> l(mu);
    FakeTransport::Reply(o, r);
  }
  void PublishEvent(const protocol::Event& e) override {
    std::lock_guard<std::mutex> l(mu);
    FakeTransport::PublishEvent(e);
  }
  protocol::Clock Clock() {
    std::lock_guard<std::mutex> l(mu);
    return last_clock;
  }
  size_t ReplyCount() {
    std::lock_guard<std::mutex> l(mu);
    return replies.size();
  }
  protocol::Reply LastReply() {
    std::lock_guard<std::mutex> l(mu);
    return replies.back().data;
  }
  std::mutex mu;
  protocol::Clock last_clock;
  int clock_count = 0;
};

template <class F>
bool WaitFor(F ok, std::chrono::milliseconds limit = 3000ms) {
  const auto end = std::chrono::steady_clock::now() + limit;
  while (std::chrono::steady_clock::now() < end) {
    if (ok()) return true;
    std::this_thread::sleep_for(2ms);
  }
  return ok();
}

TEST(ServerLoop, PauseStepResumeAndStop) {
  ServerConfig config;
  config.fleet.push_back({});
  config.fleet[0].id = "a";
  config.fleet[0].model = "viscous";
  LockedTransport transport;
  ServerLoop loop(config, transport);
  loop.world().SpawnFleet(0.0);
  std::thread sim([&] { loop.Run(); });

  // Real time at 100 Hz: ticks advance sim time by 10 ms each.
  ASSERT_TRUE(WaitFor([&] { return transport.Clock().tick >= 10; }));
  protocol::Clock c = transport.Clock();
  EXPECT_NEAR(c.sim_time, 0.01 * static_cast<double>(c.tick), 1e-9);

  loop.Post({PauseCommand{}, RequestOrigin{}});
  ASSERT_TRUE(WaitFor([&] { return transport.ReplyCount() == 1; }));
  const uint64_t paused_at = transport.Clock().tick;
  EXPECT_TRUE(transport.Clock().paused);
  std::this_thread::sleep_for(100ms);
  EXPECT_EQ(transport.Clock().tick, paused_at);

  RequestOrigin step_origin;
  step_origin.seq = 7;
  loop.Post({StepCommand{5}, step_origin});
  ASSERT_TRUE(WaitFor([&] { return transport.ReplyCount() == 2; }));
  EXPECT_TRUE(transport.LastReply().ok());
  EXPECT_EQ(transport.LastReply().tick, paused_at + 5);
  std::this_thread::sleep_for(50ms);
  EXPECT_EQ(transport.Clock().tick, paused_at + 5);

  loop.Post({ResumeCommand{}, RequestOrigin{}});
  loop.Post({StepCommand{1}, RequestOrigin{}});  // running: rejected
  ASSERT_TRUE(WaitFor([&] { return transport.ReplyCount() == 4; }));
  EXPECT_EQ(transport.LastReply().code, ErrorCode::kBadRequest);
  ASSERT_TRUE(WaitFor([&] { return transport.Clock().tick >= paused_at + 10; }));

  loop.Post({SetRateCommand{0.0, 0.0, TimeMode::kAsFastAsPossible}, RequestOrigin{}});
  ASSERT_TRUE(WaitFor([&] { return transport.Clock().as_fast_as_possible; }));
  const uint64_t before = transport.Clock().tick;
  // As fast as possible: far more than the 100 Hz rate would give in 100 ms.
  std::this_thread::sleep_for(100ms);
  EXPECT_GT(transport.Clock().tick, before + 50);

  loop.Post({SetRateCommand{-1.0, 0.0, TimeMode::kKeep}, RequestOrigin{}});
  ASSERT_TRUE(WaitFor([&] { return transport.ReplyCount() == 6; }));
  EXPECT_EQ(transport.LastReply().code, ErrorCode::kInvalidParameter);

  const auto stop_asked = std::chrono::steady_clock::now();
  loop.Stop();
  sim.join();
  EXPECT_LT(std::chrono::steady_clock::now() - stop_asked, 500ms);
}

// Issue 11, defect 1: `rate --hz 1e-300` used to make one tick 1e300 s long (every moving
// instance faulted, simulated time stuck at 1e300 for good), `--hz 0.001` one tick of 1000 s.
// A rate outside [1, 10000] Hz, or one that makes a tick longer than 1 s, is refused with
// INVALID_PARAMETER and changes nothing: the world keeps ticking 10 ms per tick.
TEST(ServerLoop, RefusesARateThatMakesATickTooLong) {
  ServerConfig config;
  config.fleet.resize(1);
  config.fleet[0].id = "a";
  config.fleet[0].model = "viscous";
  config.fleet[0].goal = control::PeriodicGoal{{2.0, 1.0}};
  LockedTransport transport;
  ServerLoop loop(config, transport);
  loop.world().SpawnFleet(0.0);
  std::thread sim([&] { loop.Run(); });
  ASSERT_TRUE(WaitFor([&] { return transport.Clock().tick >= 3; }));
  size_t replies = 0;
  for (const double hz : {1e-300, 0.001, 0.5, 1e5, -1.0}) {
    loop.Post({SetRateCommand{hz, 0.0, TimeMode::kKeep}, RequestOrigin{}});
    ASSERT_TRUE(WaitFor([&] { return transport.ReplyCount() == replies + 1; }));
    ++replies;
    EXPECT_EQ(transport.LastReply().code, ErrorCode::kInvalidParameter) << hz;
    EXPECT_EQ(transport.LastReply().message.rfind("rate_hz: must be in [1, 10000] Hz", 0), 0u)
        << transport.LastReply().message;
  }
  // In range: accepted, and the ticks are 5 ms from then on.
  loop.Post({SetRateCommand{200.0, 0.0, TimeMode::kKeep}, RequestOrigin{}});
  ASSERT_TRUE(WaitFor([&] { return transport.ReplyCount() == replies + 1; }));
  ++replies;
  EXPECT_TRUE(transport.LastReply().ok()) << transport.LastReply().message;
  const protocol::Clock before = transport.Clock();
  ASSERT_TRUE(WaitFor([&] { return transport.Clock().tick >= before.tick + 5; }));
  const protocol::Clock after = transport.Clock();
  EXPECT_EQ(after.rate_hz, 200.0);
  EXPECT_NEAR(after.sim_time - before.sim_time,
              0.005 * static_cast<double>(after.tick - before.tick), 1e-9);
  loop.Stop();
  sim.join();
  EXPECT_TRUE(transport.EventsOf(EventKind::kFault).empty());
}

// Issue 11, defect 2: `rate --rtf 1e6` was accepted (135 missed ticks, 6 of 16 instances in
// FAULT). A real-time factor that makes a tick longer than 1 s is refused with INVALID_PARAMETER
// and a message that points to as-fast-as-possible; rtf 100 at 100 Hz (1 s ticks) is stepped.
TEST(ServerLoop, RefusesARealTimeFactorItCannotStep) {
  ServerConfig config;
  config.fleet.resize(1);
  config.fleet[0].id = "a";
  config.fleet[0].model = "viscous";
  config.fleet[0].goal = control::PeriodicGoal{{2.0, 1.0}};
  LockedTransport transport;
  ServerLoop loop(config, transport);
  loop.world().SpawnFleet(0.0);
  std::thread sim([&] { loop.Run(); });
  ASSERT_TRUE(WaitFor([&] { return transport.Clock().tick >= 3; }));
  loop.Post({SetRateCommand{0.0, 1e6, TimeMode::kKeep}, RequestOrigin{}});
  ASSERT_TRUE(WaitFor([&] { return transport.ReplyCount() == 1; }));
  EXPECT_EQ(transport.LastReply().code, ErrorCode::kInvalidParameter);
  EXPECT_NE(transport.LastReply().message.find("--afap"), std::string::npos)
      << transport.LastReply().message;
  // As fast as possible does not lift the bound: its ticks have the same dt.
  loop.Post({SetRateCommand{0.0, 101.0, TimeMode::kAsFastAsPossible}, RequestOrigin{}});
  ASSERT_TRUE(WaitFor([&] { return transport.ReplyCount() == 2; }));
  EXPECT_EQ(transport.LastReply().code, ErrorCode::kInvalidParameter);
  EXPECT_EQ(transport.Clock().rtf, 1.0);
  EXPECT_FALSE(transport.Clock().as_fast_as_possible);
  loop.Post({SetRateCommand{0.0, 100.0, TimeMode::kKeep}, RequestOrigin{}});
  ASSERT_TRUE(WaitFor([&] { return transport.ReplyCount() == 3; }));
  EXPECT_TRUE(transport.LastReply().ok()) << transport.LastReply().message;
  ASSERT_TRUE(WaitFor([&] { return transport.Clock().rtf == 100.0; }));
  loop.Stop();
  sim.join();
}

// A goal whose plan takes a third of a second (a shooting speed plan on the compliant sleigh)
// is planned off the simulation thread: the other instance steps on time meanwhile, and the
// reply comes when the plan is applied. Planned on the simulation thread (before the planner
// thread) the same goal made the loop miss about 34 ticks.
TEST(ServerLoop, PlanningDoesNotHoldUpTheFleet) {
  ServerConfig config;
  config.fleet.resize(2);
  config.fleet[0].id = "runner";
  config.fleet[0].model = "viscous";
  config.fleet[0].goal = control::PeriodicGoal{{2.0, 1.0}};
  config.fleet[1].id = "planned";
  config.fleet[1].model = "compliant";
  LockedTransport transport;
  ServerLoop loop(config, transport);
  loop.world().SpawnFleet(0.0);
  std::thread sim([&] { loop.Run(); });
  ASSERT_TRUE(WaitFor([&] { return transport.Clock().tick >= 10; }));

  control::SpeedHeadingGoal speed;  // Shooting.SpeedGoalOnTheCompliantSleigh's goal
  speed.speed = 0.5;
  speed.Omega = 1.5;
  const protocol::Clock before = transport.Clock();
  const auto posted = std::chrono::steady_clock::now();
  loop.Post({GoalCommand{"planned", speed}, RequestOrigin{}});
  ASSERT_TRUE(WaitFor([&] { return transport.ReplyCount() == 1; }, 10s));
  const double planning =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - posted).count();
  const protocol::Clock after = transport.Clock();
  loop.Stop();
  sim.join();

  EXPECT_TRUE(transport.LastReply().ok()) << transport.LastReply().message;
  // The test means something only if the plan took several ticks.
  ASSERT_GT(planning, 0.1);
  // Ticks went on while it was planned. Had the plan run on the simulation thread, no tick could
  // have run during it (the scheduler skips the deadlines it missed: one tick after the plan,
  // and 100 * planning missed). The bounds are about that difference, not about this machine's
  // lateness: a 2-core machine that other builds load misses real deadlines too (18 of 70 seen at
  // load 8), so at least half the ticks of the planning time must have run, and at most half of
  // them missed.
  const double expected = 100.0 * planning;
  EXPECT_GE(static_cast<double>(after.tick - before.tick), 0.5 * expected) << planning << " s";
  EXPECT_LE(static_cast<double>(after.missed_ticks - before.missed_ticks), 0.5 * expected)
      << planning << " s";
  EXPECT_EQ(loop.world().fleet().Find("planned")->mode(), ControlMode::kSpeedHeading);
}

// The command watchdog counts wall time only while the world moves: a pause longer than the
// command timeout followed by a step does not fire it; running that long does.
TEST(ServerLoop, PausedTimeDoesNotCountForTheCommandTimeoutWhenStepping) {
  ServerConfig config;
  config.fleet.push_back({});
  config.fleet[0].id = "a";
  config.fleet[0].model = "viscous";
  config.fleet[0].command_timeout = 0.2;
  LockedTransport transport;
  ServerLoop loop(config, transport);
  loop.world().SpawnFleet(0.0);
  std::thread sim([&] { loop.Run(); });
  auto timeouts = [&] {
    std::lock_guard<std::mutex> l(transport.mu);
    return transport.EventsOf(EventKind::kCommandTimeout).size();
  };
  loop.Post({TorqueCommand{"a", 0.5, TorqueSource::kRequest}, RequestOrigin{}});
  loop.Post({PauseCommand{}, RequestOrigin{}});
  ASSERT_TRUE(WaitFor([&] { return transport.ReplyCount() == 2; }));
  std::this_thread::sleep_for(400ms);  // paused for twice the timeout
  loop.Post({StepCommand{5}, RequestOrigin{}});
  ASSERT_TRUE(WaitFor([&] { return transport.ReplyCount() == 3; }));
  EXPECT_EQ(timeouts(), 0u);
  // Running: the watchdog fires after 0.2 s without a command.
  loop.Post({ResumeCommand{}, RequestOrigin{}});
  EXPECT_TRUE(WaitFor([&] { return timeouts() == 1; }));
  loop.Stop();
  sim.join();
}

// Deadlines count from Run, not from construction: sleighd spawns its fleet and starts DDS in
// between. Before the fix a gap of 2 s alone counted as 200 missed ticks; after it, only what the
// machine's load makes the loop miss (38 measured in 20 ticks at load average 9).
TEST(ServerLoop, TimeBeforeRunIsNotMissed) {
  ServerConfig config;
  LockedTransport transport;
  ServerLoop loop(config, transport);
  std::this_thread::sleep_for(2s);
  std::thread sim([&] { loop.Run(); });
  ASSERT_TRUE(WaitFor([&] { return transport.Clock().tick >= 20; }));
  loop.Stop();
  sim.join();
  EXPECT_LT(transport.Clock().missed_ticks, 100u);
}

}  // namespace
}  // namespace sleigh::server
