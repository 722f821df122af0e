// Lockstep in the server core: registration with typed errors, the barrier fed by torque answers,
// the ways a controller leaves it (unregister, kill, lost writer, timeout), re-publication of
// unanswered states; and the simulation thread in synchronous mode, ticking exactly as often as
// the controllers answer.
#include <gtest/gtest.h>

#include <chrono>
#include <mutex>
#include <optional>
#include <thread>
#include <tuple>

#include "fake_transport.h"
#include "sleigh/server/server_loop.h"
#include "sleigh/server/world.h"

namespace sleigh::server {
namespace {

using namespace std::chrono_literals;
using testing::FakeTransport;

constexpr double kDt = 0.01;  // [s]

class LockstepWorld : public ::testing::Test {
 protected:
  LockstepWorld() : world_(config_, transport_) {
    for (const char* id : {"a", "b"}) Request(SpawnCommand{Spec(id, "viscous")});
    Request(SpawnCommand{Spec("free", "chaplygin")});
  }
  static InstanceSpec Spec(const std::string& id, const std::string& model) {
    InstanceSpec s;
    s.id = id;
    s.model = model;
    return s;
  }
  protocol::Reply Request(FleetCommand command) {
    RequestOrigin origin;
    origin.seq = ++seq_;
    world_.Handle(std::move(command), origin, wall_);
    EXPECT_FALSE(transport_.replies.empty());
    return transport_.replies.back().data;
  }
  void Answer(const std::string& id, double tau, uint64_t answers) {
    world_.Handle(TorqueCommand{id, tau, TorqueSource::kTopic, answers}, std::nullopt, wall_);
  }
  size_t Events(EventKind kind) const { return transport_.EventsOf(kind).size(); }

  ServerConfig config_;
  FakeTransport transport_;
  World world_;
  uint64_t seq_ = 0;
  double wall_ = 0.0;
};

TEST_F(LockstepWorld, RegistrationIsTypedAndOncePerInstance) {
  EXPECT_EQ(Request(RegisterControllerCommand{"nobody"}).code, ErrorCode::kUnknownInstance);
  EXPECT_EQ(Request(RegisterControllerCommand{"free"}).code, ErrorCode::kNotActuated);
  EXPECT_EQ(Request(UnregisterControllerCommand{"a"}).code, ErrorCode::kBadRequest);
  EXPECT_TRUE(world_.barrier().empty());  // the rejections changed nothing
  EXPECT_TRUE(world_.BarrierComplete());
  EXPECT_TRUE(Request(RegisterControllerCommand{"a"}).ok());
  EXPECT_TRUE(Request(RegisterControllerCommand{"a"}).ok());  // again: kept, no second event
  EXPECT_EQ(Events(EventKind::kControllerRegistered), 1u);
  EXPECT_FALSE(world_.BarrierComplete());
  EXPECT_TRUE(Request(UnregisterControllerCommand{"a"}).ok());
  EXPECT_EQ(Events(EventKind::kControllerUnregistered), 1u);
  EXPECT_TRUE(world_.BarrierComplete());
}

TEST_F(LockstepWorld, TorqueAnswersCompleteTheBarrierTickByTick) {
  Request(RegisterControllerCommand{"a"});
  Request(RegisterControllerCommand{"b"});
  Answer("a", 0.5, 0);  // tick 0: answers = 0 (nothing stepped) counts
  EXPECT_FALSE(world_.BarrierComplete());
  Answer("b", kDt, 0);
  EXPECT_TRUE(world_.BarrierComplete());
  world_.Tick(kDt, wall_ += kDt);
  EXPECT_FALSE(world_.BarrierComplete());
  EXPECT_EQ(world_.fleet().Find("a")->held_torque(), 0.5);  // applied over tick 1
  Answer("a", 1.0, 1);
  Answer("b", 1e9, 1);  // over the torque limit: rejected, but it answers
  EXPECT_EQ(Events(EventKind::kCommandRejected), 1u);
  EXPECT_TRUE(world_.BarrierComplete());
  EXPECT_EQ(world_.fleet().Find("b")->held_torque(), kDt);  // kept its torque
}

TEST_F(LockstepWorld, KillLostWriterAndTimeoutTakeAControllerOut) {
  for (const char* id : {"a", "b"}) Request(RegisterControllerCommand{id});
  Answer("a", 0.1, 0);
  Answer("b", 0.1, 0);
  world_.Tick(kDt, wall_ += kDt);
  Request(KillCommand{"a"});
  EXPECT_EQ(Events(EventKind::kControllerUnregistered), 1u);
  world_.Handle(TorqueWriterLost{"b"}, std::nullopt, wall_);
  EXPECT_EQ(Events(EventKind::kControllerDropped), 1u);
  EXPECT_EQ(world_.fleet().Find("b")->held_torque(), 0.0);  // the fail-safe as before
  EXPECT_TRUE(world_.BarrierComplete());

  // A controller that registers and never answers: its state is published again while the tick
  // waits, and after the timeout it is dropped.
  Request(RegisterControllerCommand{"b"});
  const size_t states = transport_.StatesOf("b").size();
  const size_t free_states = transport_.StatesOf("free").size();
  world_.LockstepWait(wall_ + 0.1, 2.0);
  ASSERT_EQ(transport_.StatesOf("b").size(), states + 1);
  EXPECT_EQ(transport_.StatesOf("b").back().seq, world_.tick());
  EXPECT_EQ(transport_.StatesOf("free").size(),
            free_states);  // only the unanswered are re-published
  world_.LockstepWait(wall_ + 2.5, 2.0);
  EXPECT_EQ(Events(EventKind::kControllerDropped), 2u);
  EXPECT_TRUE(world_.BarrierComplete());
}

// A registered controller answers every tick, so its instance's state goes out every tick whatever
// the state decimation (else every other tick would wait for the 0.1 s re-publication).
TEST(LockstepWorldDecimated, RegisteredInstancesPublishEveryTick) {
  ServerConfig config;
  config.state_decimation = 5;
  FakeTransport transport;
  World world(config, transport);
  for (const char* id : {"a", "b"}) {
    InstanceSpec spec;
    spec.id = id;
    spec.model = "viscous";
    world.Handle(SpawnCommand{spec}, RequestOrigin{}, 0.0);
  }
  world.Handle(RegisterControllerCommand{"a"}, RequestOrigin{}, 0.0);
  const size_t a0 = transport.StatesOf("a").size(), b0 = transport.StatesOf("b").size();
  for (int k = 0; k < 10; ++k) world.Tick(kDt, 0.01 * k);
  EXPECT_EQ(transport.StatesOf("a").size(), a0 + 10);
  EXPECT_EQ(transport.StatesOf("b").size(), b0 + 2);  // every 5th tick
}

// The loop in synchronous mode with a real clock: ticks run exactly when both controllers have
// answered, however long they take; with nobody registered (or paused) nothing ticks.
class CountingTransport : public FakeTransport {
 public:
  void PublishState(const StateView& s) override {
    std::lock_guard<std::mutex> l(mu);
    FakeTransport::PublishState(s);
  }
  void PublishEvent(const protocol::Event& e) override {
    std::lock_guard<std::mutex> l(mu);
    FakeTransport::PublishEvent(e);
  }
  void Reply(const RequestOrigin& o, const protocol::Reply& r) override {
    std::lock_guard<std::mutex> l(mu);
    FakeTransport::Reply(o, r);
  }
  void PublishClock(const protocol::Clock& c) override {
    std::lock_guard<std::mutex> l(mu);
    tick = c.tick;
  }
  void Publish(const protocol::Record& r) override {
    std::lock_guard<std::mutex> l(mu);
    FakeTransport::Publish(r);
  }
  std::optional<protocol::ServerInfo> FirstInfo() {
    std::lock_guard<std::mutex> l(mu);
    if (infos.empty()) return std::nullopt;
    return infos.front();
  }
  uint64_t Tick() {
    std::lock_guard<std::mutex> l(mu);
    return tick;
  }
  size_t Replies() {
    std::lock_guard<std::mutex> l(mu);
    return replies.size();
  }
  std::mutex mu;
  uint64_t tick = 0;
};

template <class F>
bool WaitFor(F ok, std::chrono::milliseconds limit = 3000ms) {
  const auto end = std::chrono::steady_clock::now() + limit;
  while (std::chrono::steady_clock::now() < end) {
    if (ok()) return true;
    std::this_thread::sleep_for(1ms);
  }
  return ok();
}

TEST(LockstepLoop, SynchronousTicksOncePerRoundOfAnswers) {
  ServerConfig config;
  config.time_mode = protocol::TimeMode::kSynchronous;
  for (const char* id : {"a", "b"}) {
    config.fleet.push_back({});
    config.fleet.back().id = id;
    config.fleet.back().model = "viscous";
  }
  CountingTransport transport;
  ServerLoop loop(config, transport);
  loop.world().SpawnFleet(0.0);
  std::thread sim([&] { loop.Run(); });
  std::this_thread::sleep_for(50ms);
  EXPECT_EQ(transport.Tick(), 0u);  // synchronous with nobody registered: no ticks

  for (const char* id : {"a", "b"}) loop.Post({RegisterControllerCommand{id}, RequestOrigin{}});
  ASSERT_TRUE(WaitFor([&] { return transport.Replies() == 2; }));
  for (uint64_t k = 0; k < 20; ++k) {
    loop.Post({TorqueCommand{"a", 0.1, TorqueSource::kTopic, k}, std::nullopt});
    std::this_thread::sleep_for(2ms);  // b is slower: the tick waits for it
    EXPECT_EQ(transport.Tick(), k) << "ticked before b answered " << k;
    loop.Post({TorqueCommand{"b", 0.2, TorqueSource::kTopic, k}, std::nullopt});
    ASSERT_TRUE(WaitFor([&] { return transport.Tick() == k + 1; })) << k;
  }
  // Step requests are allowed in a gated world, and wait for the barrier too.
  loop.Post({StepCommand{1}, RequestOrigin{}});
  std::this_thread::sleep_for(20ms);
  EXPECT_EQ(transport.Tick(), 20u);
  loop.Post({UnregisterControllerCommand{"a"}, RequestOrigin{}});
  loop.Post({UnregisterControllerCommand{"b"}, RequestOrigin{}});
  ASSERT_TRUE(
      WaitFor([&] { return transport.Tick() == 21; }));  // the step, with nobody to wait for
  std::this_thread::sleep_for(20ms);
  EXPECT_EQ(transport.Tick(), 21u);
  loop.Stop();
  sim.join();
}

// The config's pace survives the time-mode setup (a regression: as_fast_as_possible was reset).
TEST(LockstepLoop, ConfigTimeModesReachTheScheduler) {
  for (const auto& [afap, mode, expected] :
       {std::tuple{true, protocol::TimeMode::kRealtime, protocol::TimeMode::kAsFastAsPossible},
        std::tuple{false, protocol::TimeMode::kRealtime, protocol::TimeMode::kRealtime},
        std::tuple{false, protocol::TimeMode::kLockstep, protocol::TimeMode::kLockstep}}) {
    ServerConfig config;
    config.as_fast_as_possible = afap;
    config.time_mode = mode;
    CountingTransport transport;
    ServerLoop loop(config, transport);
    std::thread sim([&] { loop.Run(); });
    ASSERT_TRUE(WaitFor([&] { return transport.FirstInfo().has_value(); }));
    loop.Stop();
    sim.join();
    EXPECT_EQ(transport.FirstInfo()->time_mode, expected) << protocol::ToString(mode);
    EXPECT_EQ(transport.FirstInfo()->as_fast_as_possible, afap);
  }
}

}  // namespace
}  // namespace sleigh::server
