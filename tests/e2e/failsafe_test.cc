// kill -9 of an external torque controller: its writer's liveliness lapses and the instance
// falls back to zero torque within the lease, with an event.
#include <gtest/gtest.h>

#include <signal.h>

#include <cmath>
#include <optional>
#include <thread>

#include "e2e_support.h"

namespace sleigh::testing {
namespace {

using namespace std::chrono_literals;

TEST(FailSafe, KilledControllerFallsBackToZeroTorqueWithinItsLease) {
  constexpr double kLease = 0.5;  // [s]
  Sleighd server(R"({"name": "e2e", "fleet": [{"id": "a", "model": "viscous"}]})");
  client::Client client(TestClientOptions());
  auto events = client.SubscribeEvents();
  auto states = client.SubscribeState("a", 64);
  Process controller({Bin("sleigh-speed-controller"), "--domain", std::to_string(TestDomain()),
                      "--id", "a", "--goal", "speed:v=0.2", "--lease", "0.5"});
  // The controller is driving: a non-zero torque in external mode.
  ASSERT_TRUE(NextWhere<client::State>(
      *states,
      [](const client::State& s) {
        return s.mode == client::ControlMode::kExternal && s.tau != 0.0;
      },
      10s))
      << controller.err();
  // Its torque changes every tick (a periodic law). When a state shows a new torque, received at
  // R, the command behind it was written after R - 0.1 s: it waited at most one 10 ms tick, the
  // tick and the delivery on loopback take microseconds; the rest is slack for scheduling.
  using SteadyClock = std::chrono::steady_clock;
  SteadyClock::time_point last_change{};
  double previous_tau = std::nan("");
  auto observe = [&](const client::State& s) {
    if (s.tau != previous_tau && s.tau != 0.0) last_change = SteadyClock::now();
    previous_tau = s.tau;
  };
  const auto watch_until = SteadyClock::now() + 500ms;
  while (SteadyClock::now() < watch_until)
    if (auto s = states->Next(10ms)) observe(*s);
  controller.Signal(SIGKILL);
  const auto killed = SteadyClock::now();
  ASSERT_EQ(controller.Wait(5s), 128 + SIGKILL);
  std::optional<client::State> zero;
  const auto give_up = SteadyClock::now() + 5s;
  while (!zero && SteadyClock::now() < give_up)
    if (auto s = states->Next(10ms)) {
      if (s->tau == 0.0)
        zero = s;
      else
        observe(*s);
    }
  const auto zero_at = SteadyClock::now();
  ASSERT_TRUE(zero);
  ASSERT_NE(last_change, SteadyClock::time_point{});
  // Within the lease, plus 1 s for Cyclone's lease check, a tick and the delivery to this process
  // on a shared, loaded 2-core machine.
  EXPECT_LT(std::chrono::duration<double>(zero_at - killed).count(), kLease + 1.0);
  // And it came from the lease, not from something else: the writer was alive at
  // last_change - 0.1 s (above), so its lease could not lapse before last_change - 0.1 s + lease.
  EXPECT_GE(std::chrono::duration<double>(zero_at - last_change).count(), kLease - 0.1);
  EXPECT_EQ(zero->mode, client::ControlMode::kExternal);
  const auto lost = NextWhere<client::Event>(
      *events,
      [](const client::Event& e) {
        return e.kind == client::EventKind::kTorqueWriterLost && e.id == "a";
      },
      2s);
  ASSERT_TRUE(lost);
  EXPECT_EQ(lost->severity, client::Severity::kWarning);
  // And it stays at zero.
  const auto later =
      NextWhere<client::State>(*states, [](const client::State& s) { return s.t > 0.0; });
  ASSERT_TRUE(later);
  EXPECT_EQ(later->tau, 0.0);
}

// An instance whose integration fails goes to FAULT with CVODE's reason; the others keep
// stepping at the full rate. (max_steps 1: CVODE cannot cover a 10 ms tick in one step.)
TEST(FailSafe, AFaultyInstanceDoesNotStopTheOthers) {
  Sleighd server(R"({"name": "e2e", "paused": true, "fleet": [
    {"id": "bad", "model": "viscous", "goal": "periodic:A=2,Omega=1", "max_steps": 1},
    {"id": "good", "model": "viscous", "goal": "periodic:A=2,Omega=1"}]})");
  client::Client client(TestClientOptions());
  auto events = client.SubscribeEvents();
  auto states = client.SubscribeState("good", 64);
  ASSERT_EQ(Ctl({"resume"}).status, 0);
  const auto fault = NextWhere<client::Event>(*events, [](const client::Event& e) {
    return e.kind == client::EventKind::kFault && e.id == "bad";
  });
  ASSERT_TRUE(fault);
  EXPECT_EQ(fault->code, client::ErrorCode::kFaulted);
  EXPECT_NE(fault->text.find("CV_TOO_MUCH_WORK"), std::string::npos) << fault->text;
  const auto info = client.Info("bad", 1s);
  ASSERT_TRUE(info);
  // The catalogue entry may still be the spawn-time one for a moment.
  const auto deadline = std::chrono::steady_clock::now() + 2s;
  auto bad = info;
  while (bad->status != client::InstanceStatus::kFault &&
         std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(20ms);
    bad = client.Info("bad", 1s);
  }
  EXPECT_EQ(bad->status, client::InstanceStatus::kFault);
  EXPECT_NE(bad->status_reason.find("CV_TOO_MUCH_WORK"), std::string::npos);
  // good: one second of consecutive ticks after the fault.
  while (states->Next(0ms)) {
  }
  std::vector<client::State> got;
  const auto start = std::chrono::steady_clock::now();
  while (std::chrono::steady_clock::now() - start < 1s)
    if (auto s = states->Next(100ms)) got.push_back(*s);
  ASSERT_GT(got.size(), 80u);  // 100 Hz less what a loaded machine skips (see Fleet)
  EXPECT_EQ(got.back().status, client::InstanceStatus::kRunning);
  EXPECT_EQ(Ctl({"torque", "bad", "0.1"}).status, 21);  // FAULTED
}

}  // namespace
}  // namespace sleigh::testing
