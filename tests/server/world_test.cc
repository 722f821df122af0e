// The server core against the in-process fake transport: typed errors that change nothing,
// zero-order hold of external torque, server-side controllers inside the right-hand side,
// fail-safes, fault isolation, catalogue changes.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <limits>
#include <memory>
#include <optional>

#include "fake_transport.h"
#include "manual_planner.h"
#include "sleigh/models/model.h"
#include "sleigh/server/world.h"
#include "sleigh/sim/integrator.h"

namespace sleigh::server {
namespace {

using testing::FakeTransport;

constexpr double kDt = 0.01;  // [s] one tick at 100 Hz, rtf 1
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

InstanceSpec Spec(const std::string& id, const std::string& model) {
  InstanceSpec s;
  s.id = id;
  s.model = model;
  return s;
}

using testing::ManualPlanner;

class WorldTest : public ::testing::Test {
 protected:
  WorldTest() : world_(config_, transport_) {}

  // Handles a command as a request without expecting a reply yet; returns its seq.
  uint64_t Send(FleetCommand command) {
    RequestOrigin origin;
    origin.seq = ++seq_;
    world_.Handle(std::move(command), origin, wall_);
    return seq_;
  }
  // The reply to request `seq`, if there is one.
  std::optional<protocol::Reply> ReplyTo(uint64_t seq) const {
    for (const auto& r : transport_.replies)
      if (r.origin.seq == seq) return r.data;
    return std::nullopt;
  }

  // Handles a command as a request and returns the reply.
  protocol::Reply Request(FleetCommand command) {
    RequestOrigin origin;
    origin.seq = ++seq_;
    world_.Handle(std::move(command), origin, wall_);
    EXPECT_FALSE(transport_.replies.empty());
    EXPECT_EQ(transport_.replies.back().origin.seq, seq_);
    return transport_.replies.back().data;
  }
  void Ticks(int n) {
    for (int i = 0; i < n; ++i) {
      wall_ += kDt;
      world_.Tick(kDt, wall_);
    }
  }
  const Instance& Get(const std::string& id) {
    const Instance* i = world_.fleet().Find(id);
    EXPECT_NE(i, nullptr) << id;
    return *i;
  }
  std::vector<double> StateOf(const std::string& id) {
    const Instance& i = Get(id);
    return std::vector<double>(i.state(), i.state() + i.model().nx());
  }

  ServerConfig config_;
  FakeTransport transport_;
  World world_;
  uint64_t seq_ = 0;
  double wall_ = 0.0;
};

TEST_F(WorldTest, SpawnPublishesTheCatalogueEntryAndRepliesWithTheId) {
  const protocol::Reply r = Request(SpawnCommand{Spec("", "viscous")});
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_EQ(r.id, "viscous-1");
  ASSERT_EQ(transport_.catalogue.count("viscous-1"), 1u);
  const protocol::InstanceInfo& s = transport_.catalogue["viscous-1"];
  EXPECT_EQ(s.model, "viscous");
  EXPECT_EQ(s.velocity_names, (std::vector<std::string>{"u", "omega"}));
  EXPECT_TRUE(s.shape_names.empty());
  EXPECT_EQ(s.params.at("c"), 0.5);
  EXPECT_EQ(s.torque_limit, config_.defaults.torque_limit);
  EXPECT_EQ(Request(SpawnCommand{Spec("", "viscous")}).id, "viscous-2");
  EXPECT_EQ(transport_.EventsOf(EventKind::kSpawned).size(), 2u);
}

// Every rejected spawn leaves the fleet, the catalogue and the other instances as they were.
TEST_F(WorldTest, BadSpawnsGetTypedErrorsAndChangeNothing) {
  ASSERT_TRUE(Request(SpawnCommand{Spec("a", "viscous")}).ok());
  Ticks(3);
  const std::vector<double> before = StateOf("a");
  const size_t catalogue_changes = transport_.instance_publishes;

  auto expect = [&](InstanceSpec spec, ErrorCode code, const std::string& names) {
    const protocol::Reply r = Request(SpawnCommand{std::move(spec)});
    EXPECT_EQ(r.code, code) << r.message;
    EXPECT_NE(r.message.find(names), std::string::npos) << r.message;
  };
  expect(Spec("a", "viscous"), ErrorCode::kDuplicateId, "'a'");
  expect(Spec("b", "hovercraft"), ErrorCode::kUnknownModel, "hovercraft");
  InstanceSpec bad_m = Spec("b", "viscous");
  bad_m.params["m"] = -1.0;
  expect(bad_m, ErrorCode::kInvalidParameter, "params.m: must be > 0");
  InstanceSpec unknown_param = Spec("b", "viscous");
  unknown_param.params["mass"] = 1.0;
  expect(unknown_param, ErrorCode::kInvalidParameter, "params.mass");
  InstanceSpec bad_init = Spec("b", "viscous");
  bad_init.init["omega2"] = 1.0;
  expect(bad_init, ErrorCode::kInvalidState, "init.omega2");
  InstanceSpec nan_init = Spec("b", "viscous");
  nan_init.init["u"] = kNaN;
  expect(nan_init, ErrorCode::kInvalidState, "init.u");
  expect(Spec("has space", "viscous"), ErrorCode::kInvalidParameter, "id:");
  expect(Spec(std::string(64, 'x'), "viscous"), ErrorCode::kInvalidParameter, "id:");
  InstanceSpec bad_limit = Spec("b", "viscous");
  bad_limit.torque_limit = 0.0;
  expect(bad_limit, ErrorCode::kInvalidParameter, "torque_limit");
  InstanceSpec bad_rtol = Spec("b", "viscous");
  bad_rtol.rtol = 2.0;
  expect(bad_rtol, ErrorCode::kInvalidParameter, "rtol");
  InstanceSpec unactuated_goal = Spec("b", "chaplygin");
  unactuated_goal.goal = control::PeriodicGoal{{1.0, 1.0}};
  expect(unactuated_goal, ErrorCode::kNotActuated, "actuator");
  InstanceSpec bad_goal = Spec("b", "viscous");
  bad_goal.goal = control::SpeedHeadingGoal{-0.2};
  expect(bad_goal, ErrorCode::kInvalidGoal, "goal.speed");
  InstanceSpec strong_goal = Spec("b", "viscous");
  strong_goal.goal = control::PeriodicGoal{{150.0, 1.0}};  // A > the default limit of 100 N m
  expect(strong_goal, ErrorCode::kTorqueLimit, "limit");

  EXPECT_EQ(world_.fleet().Ids(), std::vector<std::string>{"a"});
  EXPECT_EQ(transport_.instance_publishes, catalogue_changes);  // not one entry re-published
  EXPECT_EQ(StateOf("a"), before);
  EXPECT_EQ(transport_.EventsOf(EventKind::kCommandRejected).size(), 13u);
}

TEST_F(WorldTest, CapacityIsEnforced) {
  config_.capacity = 1;
  World small(config_, transport_);
  small.Handle(SpawnCommand{Spec("a", "viscous")}, RequestOrigin{}, 0.0);
  small.Handle(SpawnCommand{Spec("b", "viscous")}, RequestOrigin{}, 0.0);
  EXPECT_EQ(transport_.replies.back().data.code, ErrorCode::kCapacity);
  EXPECT_EQ(small.fleet().size(), 1u);
}

// A torque command is held from the tick after it arrives: exactly what an offline integration
// with tau switched at that tick boundary gives (same integrator and the same stop times at
// every tick, so equal to round-off).
TEST_F(WorldTest, ExternalTorqueIsAZeroOrderHoldFromTheNextTick) {
  ASSERT_TRUE(Request(SpawnCommand{Spec("a", "viscous")}).ok());
  Ticks(2);
  ASSERT_TRUE(Request(TorqueCommand{"a", 0.7, TorqueSource::kRequest}).ok());
  EXPECT_EQ(Get("a").mode(), ControlMode::kExternal);
  EXPECT_EQ(transport_.catalogue["a"].mode, ControlMode::kExternal);
  Ticks(3);

  const auto model = models::MakeModel("viscous");
  sim::Integrator offline(*model);
  offline.Reset(0.0, models::InitialState(*model, {}));
  auto zero = [](double, const double*) { return 0.0; };
  auto held = [](double, const double*) { return 0.7; };
  for (int k = 1; k <= 2; ++k) ASSERT_TRUE(offline.AdvanceTo(k * kDt, zero).ok());
  offline.MarkDiscontinuity();
  for (int k = 3; k <= 5; ++k) ASSERT_TRUE(offline.AdvanceTo(k * kDt, held).ok());
  const std::vector<double> got = StateOf("a");
  for (int i = 0; i < model->nx(); ++i) EXPECT_NEAR(got[i], offline.state()[i], 1e-12) << i;
  EXPECT_EQ(transport_.StatesOf("a").back().tau, 0.7);
}

TEST_F(WorldTest, BadTorqueCommandsAreRejectedAndChangeNothing) {
  InstanceSpec periodic = Spec("a", "viscous");
  periodic.goal = control::PeriodicGoal{{2.0, 1.0}};
  ASSERT_TRUE(Request(SpawnCommand{periodic}).ok());
  ASSERT_TRUE(Request(SpawnCommand{Spec("c", "chaplygin")}).ok());
  Ticks(2);
  const auto expect = [&](TorqueCommand cmd, ErrorCode code) {
    const protocol::Reply r = Request(cmd);
    EXPECT_EQ(r.code, code) << r.message;
  };
  expect({"a", kNaN, TorqueSource::kRequest}, ErrorCode::kInvalidTorque);
  expect({"a", std::numeric_limits<double>::infinity(), TorqueSource::kRequest},
         ErrorCode::kInvalidTorque);
  expect({"a", 100.5, TorqueSource::kRequest}, ErrorCode::kTorqueLimit);
  expect({"nobody", 1.0, TorqueSource::kRequest}, ErrorCode::kUnknownInstance);
  expect({"c", 1.0, TorqueSource::kRequest}, ErrorCode::kNotActuated);
  // Still on its periodic goal, untouched.
  EXPECT_EQ(Get("a").mode(), ControlMode::kPeriodic);
  EXPECT_TRUE(Get("a").has_controller());
  EXPECT_EQ(transport_.catalogue["a"].mode, ControlMode::kPeriodic);
  EXPECT_TRUE(transport_.EventsOf(EventKind::kGoalCancelled).empty());
  const auto rejected = transport_.EventsOf(EventKind::kCommandRejected);
  ASSERT_EQ(rejected.size(), 5u);
  EXPECT_EQ(rejected[0].code, ErrorCode::kInvalidTorque);
  EXPECT_EQ(rejected[0].id, "a");
}

TEST_F(WorldTest, TorqueCommandCancelsTheGoalWithAnEvent) {
  InstanceSpec periodic = Spec("a", "viscous");
  periodic.goal = control::PeriodicGoal{{2.0, 1.0}};
  ASSERT_TRUE(Request(SpawnCommand{periodic}).ok());
  ASSERT_TRUE(Request(TorqueCommand{"a", 0.1, TorqueSource::kTopic}).ok());
  EXPECT_EQ(Get("a").mode(), ControlMode::kExternal);
  EXPECT_FALSE(Get("a").has_controller());
  const auto cancelled = transport_.EventsOf(EventKind::kGoalCancelled);
  ASSERT_EQ(cancelled.size(), 1u);
  EXPECT_NE(cancelled[0].text.find("periodic"), std::string::npos);
}

// The server-side periodic controller runs inside the right-hand side: the same trajectory as
// integrating tau(t) = A sin(Omega t) offline in one go (tick boundaries are stop times only).
TEST_F(WorldTest, ServerSideControllerRunsInsideTheRightHandSide) {
  InstanceSpec periodic = Spec("a", "viscous");
  periodic.goal = control::PeriodicGoal{{2.0, 1.0}};
  ASSERT_TRUE(Request(SpawnCommand{periodic}).ok());
  Ticks(100);
  const auto model = models::MakeModel("viscous");
  sim::Integrator offline(*model);
  offline.Reset(0.0, models::InitialState(*model, {}));
  auto tau = [](double t, const double*) { return 2.0 * std::sin(t); };
  for (int k = 1; k <= 100; ++k) ASSERT_TRUE(offline.AdvanceTo(k * kDt, tau).ok());
  const std::vector<double> got = StateOf("a");
  for (int i = 0; i < model->nx(); ++i) EXPECT_NEAR(got[i], offline.state()[i], 1e-12) << i;
  EXPECT_NEAR(transport_.StatesOf("a").back().tau, 2.0 * std::sin(1.0), 1e-12);
  EXPECT_EQ(transport_.controller_status.size(), 10u);  // every status_decimation = 10 ticks
}

// The instance's torque limit holds for server-side closed-loop controllers too: the Kresling
// well switch's PD law (K_p = 400) asks for 565 N m from the default state. The applied torque
// is saturated inside the right-hand side, State.tau shows the applied value and one
// torque_saturated event says so. Under the default 100 N m the saturated PD cannot push the
// shape over the barrier (it stalls at alpha ~ 1.8, well 1 is 1.88, the target 0.47; measured:
// it needs about 240 N m); with a limit of 300 N m it switches in about 3 s, as unsaturated.
TEST_F(WorldTest, ClosedLoopTorqueIsSaturatedAtTheLimit) {
  control::WellGoal well;
  well.well = 0;
  // min_at_limit: published states at the limit (the stalled one sits there, the strong one
  // crosses it in a few ticks).
  auto run = [&](const std::string& id, std::optional<double> limit, size_t min_at_limit) {
    InstanceSpec spec = Spec(id, "kresling");
    spec.goal = well;
    spec.torque_limit = limit;
    EXPECT_TRUE(Request(SpawnCommand{spec}).ok());
    double peak = 0.0;
    size_t at_limit = 0;
    for (int k = 0; k < 1000 && !Get(id).ControllerStatus().converged; ++k) {  // 10 s
      Ticks(1);
      const double tau = transport_.StatesOf(id).back().tau;
      peak = std::max(peak, std::abs(tau));
      at_limit += std::abs(tau) == Get(id).torque_limit();
    }
    EXPECT_EQ(peak, Get(id).torque_limit()) << id;  // exactly the limit, never above
    EXPECT_GE(at_limit, min_at_limit) << id;
    return Get(id).ControllerStatus().converged;
  };
  EXPECT_FALSE(run("weak", std::nullopt, 900));  // default limit 100 N m: stalled at the limit
  EXPECT_EQ(Get("weak").status(), InstanceStatus::kRunning);
  EXPECT_TRUE(run("strong", 300.0, 1));
  const auto saturated = transport_.EventsOf(EventKind::kTorqueSaturated);
  ASSERT_EQ(saturated.size(), 2u);  // once per instance, not once per tick
  EXPECT_EQ(saturated[0].id, "weak");
  EXPECT_EQ(saturated[0].severity, Severity::kWarning);
  EXPECT_NE(saturated[0].text.find("100 N m"), std::string::npos) << saturated[0].text;
  EXPECT_EQ(saturated[1].id, "strong");
  // A new goal re-arms the report: back to well 1 saturates again.
  well.well = 1;
  ASSERT_TRUE(Request(GoalCommand{"strong", well}).ok());
  Ticks(100);
  EXPECT_EQ(transport_.EventsOf(EventKind::kTorqueSaturated).size(), 3u);
}

// One instance that cannot integrate goes to FAULT with CVODE's reason; the other steps on
// exactly as if it were alone.
TEST_F(WorldTest, AFaultStopsOnlyThatInstance) {
  InstanceSpec good = Spec("good", "viscous");
  good.goal = control::PeriodicGoal{{2.0, 1.0}};
  InstanceSpec bad = good;
  bad.id = "bad";
  bad.max_steps = 1;  // CVODE needs more than one internal step per 10 ms tick: CV_TOO_MUCH_WORK
  ASSERT_TRUE(Request(SpawnCommand{bad}).ok());
  ASSERT_TRUE(Request(SpawnCommand{good}).ok());
  Ticks(50);

  EXPECT_EQ(Get("bad").status(), InstanceStatus::kFault);
  EXPECT_NE(Get("bad").fault_reason().find("CV_TOO_MUCH_WORK"), std::string::npos)
      << Get("bad").fault_reason();
  EXPECT_EQ(transport_.catalogue["bad"].status, InstanceStatus::kFault);
  const auto faults = transport_.EventsOf(EventKind::kFault);
  ASSERT_EQ(faults.size(), 1u);
  EXPECT_EQ(faults[0].id, "bad");
  EXPECT_EQ(faults[0].code, ErrorCode::kFaulted);
  EXPECT_EQ(transport_.StatesOf("good").size(), 51u);  // spawn + 50 ticks
  const auto bad_states = transport_.StatesOf("bad");
  ASSERT_EQ(bad_states.size(), 2u);  // spawn + the fault
  EXPECT_EQ(bad_states.back().status, InstanceStatus::kFault);

  FakeTransport alone_transport;
  World alone(config_, alone_transport);
  alone.Handle(SpawnCommand{good}, std::nullopt, 0.0);
  for (int i = 0; i < 50; ++i) alone.Tick(kDt, 0.0);
  const Instance* ref = alone.fleet().Find("good");
  for (int i = 0; i < ref->model().nx(); ++i) EXPECT_EQ(StateOf("good")[i], ref->state()[i]) << i;

  EXPECT_EQ(Request(TorqueCommand{"bad", 0.1, TorqueSource::kRequest}).code, ErrorCode::kFaulted);
  ASSERT_TRUE(Request(ResetCommand{"bad", {}}).ok());
  EXPECT_EQ(Get("bad").status(), InstanceStatus::kRunning);
  EXPECT_EQ(transport_.catalogue["bad"].status, InstanceStatus::kRunning);
}

// Issue 11, cosmetic: a torque a hair above the limit said "|100| N m exceeds the instance's
// limit 100 N m". The message shows the digits that tell the two apart.
TEST_F(WorldTest, ATorqueJustAboveTheLimitSaysByHowMuch) {
  ASSERT_TRUE(Request(SpawnCommand{Spec("a", "viscous")}).ok());
  const protocol::Reply r = Request(TorqueCommand{"a", 100.00000000000001, TorqueSource::kRequest});
  EXPECT_EQ(r.code, ErrorCode::kTorqueLimit);
  EXPECT_EQ(r.message, "tau: |100.00000000000001| N m exceeds the instance's limit 100 N m");
}

// Issue 11, defect 3: `goal v1 periodic:A=1,Omega=1e300` was accepted (then 18-174 missed ticks
// and FAULT). A goal field outside what the integrator resolves is refused with INVALID_GOAL and
// changes nothing; the documented range is the catalogue's (models/limits.h).
TEST_F(WorldTest, AGoalTheIntegratorCannotResolveIsRefused) {
  InstanceSpec v = Spec("v1", "viscous");
  v.goal = control::PeriodicGoal{{1.0, 1.0}};
  ASSERT_TRUE(Request(SpawnCommand{v}).ok());
  const size_t changes = transport_.instance_publishes;
  control::PeriodicGoal fast{{1.0, 1e300}};
  protocol::Reply r = Request(GoalCommand{"v1", fast});
  EXPECT_EQ(r.code, ErrorCode::kInvalidGoal) << r.message;
  EXPECT_EQ(r.message, "goal.Omega: must be in (0, 1000], got 1e+300");
  control::SpeedHeadingGoal speed;
  speed.speed = 1e300;
  EXPECT_EQ(Request(GoalCommand{"v1", speed}).code, ErrorCode::kInvalidGoal);
  speed.speed = 0.3;
  speed.Omega = 1e5;
  EXPECT_EQ(Request(GoalCommand{"v1", speed}).code, ErrorCode::kInvalidGoal);
  InstanceSpec spawn_fast = Spec("v2", "viscous");
  spawn_fast.goal = fast;
  EXPECT_EQ(Request(SpawnCommand{spawn_fast}).code, ErrorCode::kInvalidGoal);
  EXPECT_EQ(transport_.instance_publishes, changes);
  EXPECT_EQ(Get("v1").mode(), ControlMode::kPeriodic);
  EXPECT_EQ(std::get<control::PeriodicGoal>(Get("v1").goal()).torque.Omega, 1.0);
}

// Issue 11, defect 3: a faulted instance could only be killed (`goal none` and torque were
// refused with FAULTED, and `reset` kept the goal that faulted it). It accepts `goal none` or a
// new goal while in FAULT; the goal takes effect with its reset.
TEST_F(WorldTest, AFaultedInstanceTakesANewGoalWithItsReset) {
  InstanceSpec bad = Spec("bad", "viscous");
  bad.goal = control::PeriodicGoal{{2.0, 1.0}};
  bad.max_steps = 1;  // CV_TOO_MUCH_WORK in the first tick
  ASSERT_TRUE(Request(SpawnCommand{bad}).ok());
  Ticks(1);
  ASSERT_EQ(Get("bad").status(), InstanceStatus::kFault);
  protocol::Reply r = Request(GoalCommand{"bad", control::NoGoal{}});
  EXPECT_TRUE(r.ok()) << r.message;
  EXPECT_EQ(Get("bad").mode(), ControlMode::kNone);
  EXPECT_EQ(Get("bad").status(), InstanceStatus::kFault);  // until the reset
  ASSERT_TRUE(Request(ResetCommand{"bad", {}}).ok());
  EXPECT_EQ(Get("bad").status(), InstanceStatus::kRunning);
  EXPECT_EQ(Get("bad").mode(), ControlMode::kNone);
  // And a new goal, in FAULT: planned, taken, run after the reset.
  InstanceSpec again = Spec("again", "viscous");
  again.goal = control::PeriodicGoal{{2.0, 1.0}};
  again.max_steps = 1;
  ASSERT_TRUE(Request(SpawnCommand{again}).ok());
  Ticks(1);
  ASSERT_EQ(Get("again").status(), InstanceStatus::kFault);
  r = Request(GoalCommand{"again", control::PeriodicGoal{{1.0, 2.0}}});
  EXPECT_TRUE(r.ok()) << r.message;
  EXPECT_EQ(std::get<control::PeriodicGoal>(Get("again").goal()).torque.Omega, 2.0);
  ASSERT_TRUE(Request(ResetCommand{"again", {}}).ok());
  EXPECT_EQ(Get("again").mode(), ControlMode::kPeriodic);
  EXPECT_EQ(transport_.catalogue["again"].status, InstanceStatus::kRunning);
}

// Issue 11, defect 3: one instance's integration has a work budget per tick (max_steps, 5000
// CVODE steps by default, models/limits.h) and goes to FAULT beyond it instead of costing the
// others their ticks. A stiff instance (friction/mass rate c/m = 1e12 1/s, in range) takes as
// many steps under the default as under an explicit budget of 5000: exactly the same state.
TEST_F(WorldTest, OneInstanceHasAWorkBudgetPerTick) {
  InstanceSpec stiff = Spec("stiff", "viscous");
  stiff.params = {{"m", 1e-6}, {"c", 1e6}};
  stiff.init = {{"u", 1.0}};
  InstanceSpec budget = stiff;
  budget.id = "budget";
  budget.max_steps = 5000;
  InstanceSpec good = Spec("good", "viscous");
  good.goal = control::PeriodicGoal{{2.0, 1.0}};
  ASSERT_TRUE(Request(SpawnCommand{stiff}).ok());
  ASSERT_TRUE(Request(SpawnCommand{budget}).ok());
  ASSERT_TRUE(Request(SpawnCommand{good}).ok());
  Ticks(1);
  ASSERT_EQ(Get("stiff").status(), InstanceStatus::kFault);
  EXPECT_NE(Get("stiff").fault_reason().find("CV_TOO_MUCH_WORK"), std::string::npos)
      << Get("stiff").fault_reason();
  EXPECT_EQ(Get("stiff").time(), Get("budget").time());
  EXPECT_EQ(StateOf("stiff"), StateOf("budget"));
  EXPECT_EQ(Get("good").status(), InstanceStatus::kRunning);
  EXPECT_DOUBLE_EQ(Get("good").time(), kDt);
}

// Issue 11, defect 7: values that are numbers but not sane (torque_limit 1e308, init u=1e300,
// c=1e300, m=1e300, atol 1e300, ids '-x' and '..') were accepted and faulted later, some with a
// misleading CVODE reason. Each is refused at once with a typed error naming the field and the
// catalogue's range, and changes nothing.
TEST_F(WorldTest, ValuesOutsideTheCatalogueRangesAreRefused) {
  ASSERT_TRUE(Request(SpawnCommand{Spec("a", "viscous")}).ok());
  const size_t changes = transport_.instance_publishes;
  auto expect = [&](InstanceSpec spec, ErrorCode code, const std::string& message) {
    const protocol::Reply r = Request(SpawnCommand{std::move(spec)});
    EXPECT_EQ(r.code, code) << r.message;
    EXPECT_EQ(r.message.rfind(message, 0), 0u) << r.message;
  };
  InstanceSpec s = Spec("b", "viscous");
  s.torque_limit = 1e308;
  expect(s, ErrorCode::kInvalidParameter, "torque_limit: must be in (0, 1e+06], got 1e+308");
  s = Spec("b", "viscous");
  s.init["u"] = 1e300;
  expect(s, ErrorCode::kInvalidState, "init.u: must be in [-1e+06, 1e+06], got 1e+300");
  s = Spec("b", "viscous");
  s.params["c"] = 1e300;
  expect(s, ErrorCode::kInvalidParameter, "params.c: must be in [-1e+06, 1e+06], got 1e+300");
  s = Spec("b", "viscous");
  s.params["m"] = 1e300;
  expect(s, ErrorCode::kInvalidParameter, "params.m: must be in [-1e+06, 1e+06], got 1e+300");
  s = Spec("b", "viscous");
  s.atol = 1e300;
  expect(s, ErrorCode::kInvalidParameter, "atol: must be in [1e-15, 1], got 1e+300");
  s = Spec("b", "viscous");
  s.rtol = 1e-300;
  expect(s, ErrorCode::kInvalidParameter, "rtol: must be in [1e-12, 0.1], got 1e-300");
  s = Spec("b", "viscous");
  s.command_timeout = 1e300;
  expect(s, ErrorCode::kInvalidParameter, "command_timeout: must be in [0, 86400], got 1e+300");
  s = Spec("b", "viscous");
  s.max_steps = 100000000;
  expect(s, ErrorCode::kInvalidParameter, "max_steps: must be in [1, 100000], got 1e+08");
  for (const char* id : {"-x", "..", ".", ".hidden"})
    expect(Spec(id, "viscous"), ErrorCode::kInvalidParameter, "id:");
  EXPECT_EQ(Request(ResetCommand{"a", {{"u", 1e300}}}).code, ErrorCode::kInvalidState);
  EXPECT_EQ(Request(SetParamsCommand{"a", {{"c", 1e300}}}).code, ErrorCode::kInvalidParameter);
  EXPECT_EQ(world_.fleet().Ids(), std::vector<std::string>{"a"});
  EXPECT_EQ(transport_.instance_publishes, changes);
}

TEST_F(WorldTest, CommandTimeoutZeroesTheTorqueOnceWithAnEvent) {
  InstanceSpec spec = Spec("a", "viscous");
  spec.command_timeout = 0.5;
  ASSERT_TRUE(Request(SpawnCommand{spec}).ok());
  ASSERT_TRUE(Request(TorqueCommand{"a", 1.0, TorqueSource::kRequest}).ok());
  Ticks(45);  // wall 0.45 s after the command
  EXPECT_EQ(Get("a").held_torque(), 1.0);
  EXPECT_TRUE(transport_.EventsOf(EventKind::kCommandTimeout).empty());
  Ticks(10);  // wall 0.55 s
  EXPECT_EQ(Get("a").held_torque(), 0.0);
  EXPECT_EQ(transport_.StatesOf("a").back().tau, 0.0);
  Ticks(10);
  EXPECT_EQ(transport_.EventsOf(EventKind::kCommandTimeout).size(), 1u);
  // A new command re-arms it.
  ASSERT_TRUE(Request(TorqueCommand{"a", 0.5, TorqueSource::kRequest}).ok());
  EXPECT_EQ(Get("a").held_torque(), 0.5);
}

TEST_F(WorldTest, LosingTheTorqueWriterZeroesTopicTorqueOnly) {
  ASSERT_TRUE(Request(SpawnCommand{Spec("topic", "viscous")}).ok());
  ASSERT_TRUE(Request(SpawnCommand{Spec("request", "viscous")}).ok());
  world_.Handle(TorqueCommand{"topic", 1.0, TorqueSource::kTopic}, std::nullopt, wall_);
  world_.Handle(TorqueCommand{"request", 1.0, TorqueSource::kRequest}, std::nullopt, wall_);
  world_.Handle(TorqueWriterLost{"topic"}, std::nullopt, wall_);
  world_.Handle(TorqueWriterLost{"request"}, std::nullopt, wall_);
  world_.Handle(TorqueWriterLost{"topic"}, std::nullopt, wall_);  // once is enough
  EXPECT_EQ(Get("topic").held_torque(), 0.0);
  EXPECT_EQ(Get("request").held_torque(), 1.0);
  const auto lost = transport_.EventsOf(EventKind::kTorqueWriterLost);
  ASSERT_EQ(lost.size(), 1u);
  EXPECT_EQ(lost[0].id, "topic");
}

TEST_F(WorldTest, KillRemovesFromTheCatalogue) {
  ASSERT_TRUE(Request(SpawnCommand{Spec("a", "viscous")}).ok());
  ASSERT_TRUE(Request(SpawnCommand{Spec("b", "chaplygin")}).ok());
  ASSERT_TRUE(Request(KillCommand{"a"}).ok());
  EXPECT_EQ(transport_.removed, std::vector<std::string>{"a"});
  EXPECT_EQ(transport_.catalogue.count("a"), 0u);
  EXPECT_EQ(Request(ListCommand{}).ids, std::vector<std::string>{"b"});
  EXPECT_EQ(Request(KillCommand{"a"}).code, ErrorCode::kUnknownInstance);
  Ticks(1);
  EXPECT_EQ(transport_.states.back().id, "b");
}

TEST_F(WorldTest, SetParamsValidatesAndKeepsTheState) {
  ASSERT_TRUE(Request(SpawnCommand{Spec("a", "viscous")}).ok());
  ASSERT_TRUE(Request(TorqueCommand{"a", 1.0, TorqueSource::kRequest}).ok());
  Ticks(10);
  const std::vector<double> before = StateOf("a");
  EXPECT_EQ(Request(SetParamsCommand{"a", {{"c", -1.0}}}).code, ErrorCode::kInvalidParameter);
  EXPECT_EQ(Request(SetParamsCommand{"a", {{"mass", 1.0}}}).code, ErrorCode::kInvalidParameter);
  EXPECT_EQ(transport_.catalogue["a"].params.at("c"), 0.5);
  ASSERT_TRUE(Request(SetParamsCommand{"a", {{"c", 2.0}}}).ok());
  EXPECT_EQ(transport_.catalogue["a"].params.at("c"), 2.0);
  EXPECT_EQ(transport_.catalogue["a"].params.at("m"), 1.0);
  EXPECT_EQ(StateOf("a"), before);
  EXPECT_EQ(Get("a").held_torque(), 1.0);
  Ticks(1);
  EXPECT_NEAR(Get("a").time(), 11 * kDt, 1e-12);
}

// The scaled set (eps, K, ...) can be given at spawn; set merges into the physical set the
// instance holds, so a scaled name there is refused with a message that says what set takes
// (it used to fail with "params.I_c: cannot be combined with the scaled parameter 'eps'").
TEST_F(WorldTest, SetParamsRefusesScaledNamesAndSaysWhy) {
  InstanceSpec scaled = Spec("r", "passive_rotor");
  scaled.params = {{"eps", 0.2}, {"K", 1.1}};
  ASSERT_TRUE(Request(SpawnCommand{scaled}).ok());
  const models::ParamMap spawned = transport_.catalogue["r"].params;
  EXPECT_NEAR(spawned.at("m_r"), 0.2, 1e-12);  // eps m, m = 1
  for (const models::ParamMap& p :
       {models::ParamMap{{"eps", 0.3}}, models::ParamMap{{"K", 1.2}, {"b", 1.0}}}) {
    const protocol::Reply r = Request(SetParamsCommand{"r", p});
    EXPECT_EQ(r.code, ErrorCode::kInvalidParameter);
    EXPECT_NE(
        r.message.find("scaled parameters (eps, K, m) are accepted at spawn only; set takes the "
                       "physical names m_c, I_c, m_r, I_r, a, b"),
        std::string::npos)
        << r.message;
  }
  EXPECT_EQ(transport_.catalogue["r"].params, spawned);
  // The physical names work, b (in both sets) too.
  ASSERT_TRUE(Request(SetParamsCommand{"r", {{"m_r", 0.3}, {"b", 1.5}}}).ok());
  EXPECT_EQ(transport_.catalogue["r"].params.at("m_r"), 0.3);
  EXPECT_EQ(transport_.catalogue["r"].params.at("b"), 1.5);
  // elastic_rotor's scaled set has a name of its own (l).
  ASSERT_TRUE(Request(SpawnCommand{Spec("e", "elastic_rotor")}).ok());
  const protocol::Reply l = Request(SetParamsCommand{"e", {{"l", 0.5}}});
  EXPECT_EQ(l.code, ErrorCode::kInvalidParameter);
  EXPECT_EQ(l.message.rfind("params.l: scaled parameters (eps, K, m, l)", 0), 0u) << l.message;
}

TEST_F(WorldTest, ResetReturnsToTheInitialState) {
  InstanceSpec spec = Spec("a", "chaplygin");
  ASSERT_TRUE(Request(SpawnCommand{spec}).ok());
  Ticks(20);
  ASSERT_TRUE(Request(ResetCommand{"a", {{"u", 0.3}}}).ok());
  const auto& model = Get("a").model();
  std::vector<double> expected = models::InitialState(model, {{"u", 0.3}});
  EXPECT_EQ(StateOf("a"), expected);
  EXPECT_EQ(Request(ResetCommand{"a", {{"zeta", 1.0}}}).code, ErrorCode::kInvalidState);
  EXPECT_NEAR(Get("a").time(), 20 * kDt, 1e-12);
}

TEST_F(WorldTest, StatesArePublishedEveryDecimationTicks) {
  config_.state_decimation = 5;
  FakeTransport t;
  World w(config_, t);
  w.Handle(SpawnCommand{Spec("a", "viscous")}, std::nullopt, 0.0);
  for (int i = 0; i < 20; ++i) w.Tick(kDt, 0.0);
  const auto states = t.StatesOf("a");
  ASSERT_EQ(states.size(), 5u);  // spawn + ticks 5, 10, 15, 20
  EXPECT_EQ(states[1].seq, 5u);
  EXPECT_EQ(states[4].seq, 20u);
  EXPECT_NEAR(states[4].t, 0.2, 1e-12);
}

TEST_F(WorldTest, GoalNoneStopsTheController) {
  InstanceSpec periodic = Spec("a", "viscous");
  periodic.goal = control::PeriodicGoal{{2.0, 1.0}};
  ASSERT_TRUE(Request(SpawnCommand{periodic}).ok());
  ASSERT_TRUE(Request(GoalCommand{"a", control::NoGoal{}}).ok());
  EXPECT_EQ(Get("a").mode(), ControlMode::kNone);
  Ticks(1);
  EXPECT_EQ(transport_.StatesOf("a").back().tau, 0.0);
  EXPECT_EQ(Request(GoalCommand{"nobody", control::NoGoal{}}).code, ErrorCode::kUnknownInstance);
}

// With a planner, a goal is applied when its plan is back. Meanwhile the instance keeps stepping
// in its previous mode, later commands for it wait and then apply in their order, and other
// instances are not held up.
TEST_F(WorldTest, APlannedGoalAppliesWhenItsPlanIsBackAndLaterCommandsWait) {
  ManualPlanner planner;
  world_.SetPlanner(&planner);
  ASSERT_TRUE(Request(SpawnCommand{Spec("a", "viscous")}).ok());  // no goal: at once
  ASSERT_TRUE(Request(SpawnCommand{Spec("b", "viscous")}).ok());
  EXPECT_TRUE(planner.jobs.empty());

  const uint64_t goal = Send(GoalCommand{"a", control::PeriodicGoal{{2.0, 1.0}}});
  const uint64_t torque_a = Send(TorqueCommand{"a", 0.3, TorqueSource::kRequest});
  EXPECT_FALSE(ReplyTo(goal));
  EXPECT_FALSE(ReplyTo(torque_a));  // waits behind the plan
  ASSERT_EQ(planner.jobs.size(), 1u);
  EXPECT_TRUE(Request(TorqueCommand{"b", 0.2, TorqueSource::kRequest}).ok());  // b is not held up
  Ticks(5);
  EXPECT_EQ(Get("a").mode(), ControlMode::kNone);  // the previous mode until the plan is back
  EXPECT_NEAR(Get("a").time(), 5 * kDt, 1e-12);    // and it steps on
  EXPECT_EQ(transport_.StatesOf("a").back().seq, 5u);

  planner.FinishOne(world_, wall_);
  ASSERT_TRUE(ReplyTo(goal));
  EXPECT_TRUE(ReplyTo(goal)->ok());
  EXPECT_EQ(ReplyTo(goal)->tick, 5u);  // replied when applied
  ASSERT_TRUE(ReplyTo(torque_a));      // then the torque that waited
  EXPECT_TRUE(ReplyTo(torque_a)->ok());
  EXPECT_EQ(Get("a").mode(), ControlMode::kExternal);
  ASSERT_EQ(transport_.EventsOf(EventKind::kGoalSet).size(), 1u);
  ASSERT_EQ(transport_.EventsOf(EventKind::kGoalCancelled).size(), 1u);
  EXPECT_LT(transport_.EventsOf(EventKind::kGoalSet)[0].seq,
            transport_.EventsOf(EventKind::kGoalCancelled)[0].seq);
}

// At most PlanQueue::kMaxWaiting commands wait behind one plan: the next is refused with
// BAD_REQUEST (and an event) and changes nothing; those that waited apply in their order.
TEST_F(WorldTest, AFloodBehindAPlanIsRefusedBeyondTheBound) {
  ManualPlanner planner;
  world_.SetPlanner(&planner);
  ASSERT_TRUE(Request(SpawnCommand{Spec("a", "viscous")}).ok());
  const uint64_t goal = Send(GoalCommand{"a", control::PeriodicGoal{{2.0, 1.0}}});
  for (size_t k = 1; k <= PlanQueue::kMaxWaiting;
       ++k)  // a streamed torque per sample: 0.001, ..., 1.024 N m
    world_.Handle(TorqueCommand{"a", 0.001 * static_cast<double>(k), TorqueSource::kTopic},
                  std::nullopt, wall_);
  EXPECT_EQ(world_.plans().waiting("a"), PlanQueue::kMaxWaiting);
  EXPECT_TRUE(transport_.EventsOf(EventKind::kCommandRejected).empty());
  const protocol::Reply refused = Request(TorqueCommand{"a", 5.0, TorqueSource::kRequest});
  EXPECT_EQ(refused.code, ErrorCode::kBadRequest);
  EXPECT_NE(refused.message.find("1024 commands waiting behind its plan"), std::string::npos)
      << refused.message;
  ASSERT_EQ(transport_.EventsOf(EventKind::kCommandRejected).size(), 1u);
  EXPECT_EQ(transport_.EventsOf(EventKind::kCommandRejected)[0].id, "a");
  EXPECT_EQ(world_.plans().waiting("a"), PlanQueue::kMaxWaiting);

  planner.FinishOne(world_, wall_);
  ASSERT_TRUE(ReplyTo(goal));
  EXPECT_TRUE(ReplyTo(goal)->ok());
  EXPECT_EQ(world_.plans().waiting("a"), 0u);
  EXPECT_EQ(Get("a").mode(), ControlMode::kExternal);
  EXPECT_EQ(Get("a").held_torque(),
            0.001 * static_cast<double>(PlanQueue::kMaxWaiting));  // the last one, not 5
  EXPECT_EQ(transport_.EventsOf(EventKind::kCommandRejected).size(), 1u);
}

// Issue 11, defect 8: 20 queued shooting plans of one client made every other client's spawn and
// goal TIMEOUT. Plans in flight are bounded per client (2) and in all (8): the next is refused
// at once with CAPACITY and changes nothing; a command that needs no plan is not held up.
TEST_F(WorldTest, PlansInFlightAreBoundedPerClientAndInAll) {
  ManualPlanner planner;
  world_.SetPlanner(&planner);
  for (int i = 0; i < 10; ++i)
    ASSERT_TRUE(Request(SpawnCommand{Spec("v" + std::to_string(i), "viscous")}).ok());
  auto goal_from = [&](uint8_t client, const std::string& id) {
    RequestOrigin origin;
    origin.client[0] = client;
    origin.seq = ++seq_;
    world_.Handle(GoalCommand{id, control::PeriodicGoal{{2.0, 1.0}}}, origin, wall_);
    return seq_;
  };
  const uint64_t a0 = goal_from(1, "v0");
  const uint64_t a1 = goal_from(1, "v1");
  const uint64_t a2 = goal_from(1, "v2");  // the client's third plan in flight
  EXPECT_FALSE(ReplyTo(a0) || ReplyTo(a1));
  ASSERT_TRUE(ReplyTo(a2));
  EXPECT_EQ(ReplyTo(a2)->code, ErrorCode::kCapacity) << ReplyTo(a2)->message;
  EXPECT_EQ(Get("v2").mode(), ControlMode::kNone);
  for (uint8_t c = 2; c <= 4; ++c) {  // v3..v8, two each
    goal_from(c, "v" + std::to_string(c + 1));
    goal_from(c, "v" + std::to_string(c + 4));
  }
  EXPECT_EQ(world_.plans_pending(), 8u);
  const uint64_t late = goal_from(9, "v9");  // a fresh client, but 8 plans are in flight
  ASSERT_TRUE(ReplyTo(late));
  EXPECT_EQ(ReplyTo(late)->code, ErrorCode::kCapacity);
  EXPECT_EQ(planner.jobs.size(), 8u);
  EXPECT_TRUE(Request(SpawnCommand{Spec("plain", "viscous")}).ok());  // no plan: at once
  planner.FinishOne(world_, wall_);
  ASSERT_TRUE(ReplyTo(a0));
  EXPECT_TRUE(ReplyTo(a0)->ok());
  const uint64_t again = goal_from(1, "v9");  // one of the client's two is back: planned
  EXPECT_FALSE(ReplyTo(again));
  EXPECT_EQ(world_.plans_pending(), 8u);
}

// Issue 11, defect 8: a plan that came back after the client had given up (its default timeout
// is 3 s) was applied silently. It is applied, with an event that says how late.
TEST_F(WorldTest, APlanAppliedAfterTheClientsTimeoutSaysSo) {
  ManualPlanner planner;
  world_.SetPlanner(&planner);
  ASSERT_TRUE(Request(SpawnCommand{Spec("a", "viscous")}).ok());
  const uint64_t goal = Send(GoalCommand{"a", control::PeriodicGoal{{2.0, 1.0}}});
  wall_ += 16.0;
  planner.FinishOne(world_, wall_);
  ASSERT_TRUE(ReplyTo(goal));
  EXPECT_TRUE(ReplyTo(goal)->ok());
  bool said = false;
  for (const auto& e : transport_.events)
    said = said || (e.id == "a" && e.severity == Severity::kWarning &&
                    e.text.find("16 s after") != std::string::npos);
  EXPECT_TRUE(said);
}

// A spawn with a goal enters the fleet when its plan is back; its id is reserved meanwhile (a
// second spawn of it waits and then is a duplicate; generated ids skip it).
TEST_F(WorldTest, APlannedSpawnReservesItsId) {
  ManualPlanner planner;
  world_.SetPlanner(&planner);
  InstanceSpec periodic = Spec("s", "viscous");
  periodic.goal = control::PeriodicGoal{{2.0, 1.0}};
  const uint64_t first = Send(SpawnCommand{periodic});
  InstanceSpec unnamed = periodic;
  unnamed.id.clear();
  const uint64_t second = Send(SpawnCommand{unnamed});                    // viscous-1, planned too
  const uint64_t again = Send(SpawnCommand{periodic});                    // waits behind "s"
  EXPECT_EQ(Request(SpawnCommand{Spec("", "viscous")}).id, "viscous-2");  // viscous-1 is reserved
  EXPECT_EQ(Request(ListCommand{}).ids, std::vector<std::string>{"viscous-2"});
  EXPECT_FALSE(ReplyTo(first) || ReplyTo(second) || ReplyTo(again));
  Ticks(3);
  planner.FinishOne(world_, wall_);
  ASSERT_TRUE(ReplyTo(first));
  EXPECT_EQ(ReplyTo(first)->id, "s");
  EXPECT_NEAR(Get("s").time(), 3 * kDt, 1e-12);  // starts now, in its initial state
  EXPECT_EQ(StateOf("s"), models::InitialState(Get("s").model(), {}));
  EXPECT_EQ(transport_.catalogue["s"].spawned_at, 3 * kDt);
  EXPECT_EQ(Get("s").mode(), ControlMode::kPeriodic);
  ASSERT_TRUE(ReplyTo(again));
  EXPECT_EQ(ReplyTo(again)->code, ErrorCode::kDuplicateId);
  planner.FinishOne(world_, wall_);
  EXPECT_EQ(ReplyTo(second)->id, "viscous-1");
  EXPECT_EQ(Request(ListCommand{}).ids, (std::vector<std::string>{"viscous-2", "s", "viscous-1"}));
}

// A plan that fails is a typed error when it is back, and the instance keeps what it had.
TEST_F(WorldTest, AFailedPlanChangesNothing) {
  InstanceSpec spec = Spec("a", "one_link");
  spec.goal = control::PeriodicGoal{{0.5, 1.0}};
  ASSERT_TRUE(Request(SpawnCommand{spec}).ok());
  ManualPlanner planner;
  world_.SetPlanner(&planner);
  control::PathGoal path;
  path.path = control::LinePath{};
  const uint64_t goal = Send(GoalCommand{"a", path});  // path goals: viscous only
  planner.FinishOne(world_, wall_);
  ASSERT_TRUE(ReplyTo(goal));
  EXPECT_EQ(ReplyTo(goal)->code, ErrorCode::kInvalidGoal);
  EXPECT_NE(ReplyTo(goal)->message.find("viscous"), std::string::npos) << ReplyTo(goal)->message;
  EXPECT_EQ(Get("a").mode(), ControlMode::kPeriodic);
  EXPECT_TRUE(Get("a").has_controller());
  EXPECT_EQ(transport_.EventsOf(EventKind::kCommandRejected).size(), 1u);
}

// Parameters of an instance with a goal change together with the goal's new plan.
TEST_F(WorldTest, APlannedParameterChangeAppliesWithItsPlan) {
  InstanceSpec spec = Spec("a", "viscous");
  control::SpeedHeadingGoal speed;
  speed.speed = 0.2;
  spec.goal = speed;
  ASSERT_TRUE(Request(SpawnCommand{spec}).ok());
  ManualPlanner planner;
  world_.SetPlanner(&planner);
  const uint64_t set = Send(SetParamsCommand{"a", {{"c", 1.0}}});
  EXPECT_FALSE(ReplyTo(set));
  EXPECT_EQ(transport_.catalogue["a"].params.at("c"), 0.5);
  ASSERT_EQ(planner.jobs.size(), 1u);
  EXPECT_EQ(planner.jobs.front().second.params.at("c"), 1.0);  // planned for the new parameters
  Ticks(2);
  planner.FinishOne(world_, wall_);
  ASSERT_TRUE(ReplyTo(set));
  EXPECT_TRUE(ReplyTo(set)->ok());
  EXPECT_EQ(transport_.catalogue["a"].params.at("c"), 1.0);
  EXPECT_EQ(Get("a").mode(), ControlMode::kSpeedHeading);
  EXPECT_TRUE(Get("a").has_controller());
}

// Reset keeps the goal and does not solve a shooting plan again: the copy of the controller as
// planned restarts (the plan took 0.34 s here; a reset, milliseconds), with the plan's amplitude.
TEST_F(WorldTest, ResetReusesAShootingPlan) {
  InstanceSpec spec = Spec("k", "compliant");
  control::SpeedHeadingGoal speed;  // Shooting.SpeedGoalOnTheCompliantSleigh's goal
  speed.speed = 0.5;
  speed.Omega = 1.5;
  spec.goal = speed;
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  ASSERT_TRUE(Request(SpawnCommand{spec}).ok());
  const double plan_seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  ASSERT_EQ(Get("k").ControllerStatus().method, "shooting");
  const double planned_A = Get("k").ControllerStatus().A;
  Ticks(2000);                                          // 20 s
  EXPECT_NE(Get("k").ControllerStatus().A, planned_A);  // the outer loop has adjusted it
  const auto t1 = Clock::now();
  ASSERT_TRUE(Request(ResetCommand{"k", {}}).ok());
  const double reset_seconds = std::chrono::duration<double>(Clock::now() - t1).count();
  // Re-planning would take as long as planning did; a copy takes a small part of it, whatever
  // the load of the machine.
  EXPECT_LT(reset_seconds, plan_seconds / 10.0)
      << reset_seconds << " s vs " << plan_seconds << " s";
  EXPECT_EQ(Get("k").ControllerStatus().method, "shooting");
  EXPECT_EQ(Get("k").ControllerStatus().A, planned_A);
  EXPECT_EQ(Get("k").mode(), ControlMode::kSpeedHeading);
  EXPECT_EQ(StateOf("k"), models::InitialState(Get("k").model(), {}));
}

// True when `s` is well-formed UTF-8 (no cut sequence).
bool ValidUtf8(const std::string& s) {
  for (size_t i = 0; i < s.size();) {
    const auto c = static_cast<unsigned char>(s[i]);
    const size_t n = c < 0x80           ? 1
                     : (c >> 5) == 0x6  ? 2
                     : (c >> 4) == 0xE  ? 3
                     : (c >> 3) == 0x1E ? 4
                                        : 0;
    if (n == 0 || i + n > s.size()) return false;
    for (size_t k = 1; k < n; ++k)
      if ((static_cast<unsigned char>(s[i + k]) & 0xC0) != 0x80) return false;
    i += n;
  }
  return true;
}

// Event texts are cut to the IDL bound (255 bytes) on a character boundary. Here the cut at
// byte 252 falls inside a two-byte character: "BAD_REQUEST: " (13) + 238 'a' ends at 251.
TEST_F(WorldTest, LongEventTextsAreCutOnACharacterBoundary) {
  std::string message(238, 'a');
  for (int i = 0; i < 20; ++i) message += "\xc3\xa9";  // U+00E9
  world_.Handle(InvalidCommand{ErrorCode::kBadRequest, message}, std::nullopt, wall_);
  const auto rejected = transport_.EventsOf(EventKind::kCommandRejected);
  ASSERT_EQ(rejected.size(), 1u);
  const std::string& text = rejected[0].text;
  EXPECT_LE(text.size(), 255u);
  EXPECT_TRUE(ValidUtf8(text)) << text;
  EXPECT_EQ(text, "BAD_REQUEST: " + std::string(238, 'a') + "...");
}

TEST_F(WorldTest, SpawnFleetNamesTheBadEntry) {
  config_.fleet = {Spec("a", "viscous"), Spec("b", "viscous")};
  config_.fleet[1].params["m"] = 0.0;
  World w(config_, transport_);
  try {
    w.SpawnFleet(0.0);
    FAIL() << "expected a CommandError";
  } catch (const CommandError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("fleet[1].params.m: must be > 0", 0), 0u) << e.what();
  }
}

}  // namespace
}  // namespace sleigh::server
