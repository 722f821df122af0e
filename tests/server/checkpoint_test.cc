// Crash recovery in the server core and its adapters: a world captured, written as JSON, read
// back and restored goes on as the original (states, modes, goals with their forcing phase, a
// reset's restart, FAULT); a damaged, newer or inconsistent checkpoint is refused whole; the
// state directory writes atomically and is held by one process; the loop hands checkpoints out
// once per period and once at stop.
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>
#include <thread>

#include "fake_transport.h"
#include "sleigh/server/checkpoint_json.h"
#include "sleigh/server/config_json.h"
#include "sleigh/server/server_loop.h"
#include "sleigh/server/state_dir.h"
#include "sleigh/server/world.h"

namespace sleigh::server {
namespace {

using testing::FakeTransport;
using namespace std::chrono_literals;

constexpr double kDt = 0.01;  // [s] one tick

InstanceSpec Spec(const std::string& id, const std::string& model,
                  control::Goal goal = control::NoGoal{}) {
  InstanceSpec s;
  s.id = id;
  s.model = model;
  s.goal = std::move(goal);
  return s;
}

void Request(World& world, FleetCommand command) {
  world.Handle(std::move(command), RequestOrigin{}, 0.0);
}

std::vector<double> StateOf(const World& world, const std::string& id) {
  const Instance* i = world.fleet().Find(id);
  EXPECT_NE(i, nullptr) << id;
  if (i == nullptr) return {};
  return std::vector<double>(i->state(), i->state() + i->model().nx());
}

// A fleet with every kind of thing a checkpoint keeps: an open-loop goal whose forcing phase
// counts from t = 0.2, one reset after its goal (the controller restarted at the reset), a held
// torque from a request and one from a topic, a free sleigh with its own initial state and
// parameters, a speed goal (harmonic balance), and a faulted instance.
class CheckpointTest : public ::testing::Test {
 protected:
  CheckpointTest() : world_(config_, transport_) {
    Request(world_, SpawnCommand{Spec("free", "chaplygin")});
    InstanceSpec free2 = Spec("free2", "viscous");
    free2.params = {{"c", 1.5}};
    free2.init = {{"u", 0.3}, {"omega", -0.2}};
    free2.rtol = 1e-9;
    free2.torque_limit = 7.0;
    Request(world_, SpawnCommand{free2});
    Ticks(20);
    Request(world_,
            SpawnCommand{Spec("open", "viscous", control::PeriodicGoal{{2.0, 1.3, 0.1, 0.4}})});
    Request(world_, SpawnCommand{Spec("reset", "viscous", control::PeriodicGoal{{1.0, 2.0}})});
    Request(world_, SpawnCommand{Spec("held", "viscous")});
    Request(world_, TorqueCommand{"held", 0.3, TorqueSource::kRequest});
    Request(world_, SpawnCommand{Spec("topic", "viscous")});
    Request(world_, TorqueCommand{"topic", -0.4, TorqueSource::kTopic});
    Request(world_, SpawnCommand{Spec("speed", "viscous", control::SpeedHeadingGoal{0.3})});
    InstanceSpec bad = Spec("bad", "viscous", control::PeriodicGoal{{2.0, 1.0}});
    bad.max_steps = 1;  // CVODE needs more than one internal step per tick: CV_TOO_MUCH_WORK
    Request(world_, SpawnCommand{bad});
    Ticks(31);
    Request(world_, ResetCommand{"reset", {{"u", 0.05}}});
    Ticks(17);
  }
  void Ticks(int n) {
    for (int i = 0; i < n; ++i) world_.Tick(kDt, 0.0);
  }

  ServerConfig config_;
  FakeTransport transport_;
  World world_;
};

TEST_F(CheckpointTest, ARestoredWorldGoesOnAsTheOriginal) {
  ASSERT_EQ(world_.fleet().Find("bad")->status(), InstanceStatus::kFault);
  const FleetCheckpoint captured = world_.Capture();
  const std::string text = EncodeCheckpoint(captured);
  // Every double reads back to itself: encoding what was decoded gives the same text.
  EXPECT_EQ(EncodeCheckpoint(DecodeCheckpoint(text)), text);

  FakeTransport restored_transport;
  World restored(config_, restored_transport);
  restored.Restore(DecodeCheckpoint(text), 0.0);
  EXPECT_EQ(restored.tick(), world_.tick());
  EXPECT_EQ(restored.sim_time(), world_.sim_time());
  ASSERT_EQ(restored.fleet().Ids(), world_.fleet().Ids());
  EXPECT_EQ(restored_transport.EventsOf(EventKind::kSpawned).size(), world_.fleet().size());
  for (const auto& e : restored_transport.EventsOf(EventKind::kSpawned))
    EXPECT_NE(e.text.find("restored from the checkpoint"), std::string::npos) << e.text;
  for (const std::string& id : world_.fleet().Ids()) {
    const Instance& a = *world_.fleet().Find(id);
    const Instance& b = *restored.fleet().Find(id);
    EXPECT_EQ(StateOf(restored, id), StateOf(world_, id)) << id;  // exactly
    EXPECT_EQ(b.time(), a.time()) << id;
    EXPECT_EQ(b.mode(), a.mode()) << id;
    EXPECT_EQ(b.status(), a.status()) << id;
    EXPECT_EQ(b.fault_reason(), a.fault_reason()) << id;
    EXPECT_EQ(b.goal().index(), a.goal().index()) << id;
    EXPECT_EQ(b.torque_limit(), a.torque_limit()) << id;
    EXPECT_EQ(b.Snapshot().params, a.Snapshot().params) << id;
    EXPECT_EQ(b.Snapshot().spawned_at, a.Snapshot().spawned_at) << id;
  }
  EXPECT_EQ(restored.fleet().Find("held")->held_torque(), 0.3);
  // A topic writer's torque comes back as zero (its liveliness is not known after a restart).
  EXPECT_EQ(restored.fleet().Find("topic")->mode(), ControlMode::kExternal);
  EXPECT_EQ(restored.fleet().Find("topic")->held_torque(), 0.0);

  // Both go on for 1 s. The open-loop torque, the held torque and the free dynamics are the same
  // functions of (t, x) in both, and so is the speed controller's while its period meter has not
  // completed a forcing period (2 pi s; it was planned at 0.2 s), so nothing it learned is lost:
  // the states differ only by the integrators' error (CVODE restarted without its history;
  // rtol 1e-8); 1e-6 is a hundred times that, while a forcing phase counted from the wrong t0
  // (the next test) moves the sleigh by more than a millimetre within the second.
  for (int i = 0; i < 100; ++i) {
    world_.Tick(kDt, 0.0);
    restored.Tick(kDt, 0.0);
  }
  for (const std::string id : {"free", "free2", "open", "reset", "held", "speed"}) {
    const std::vector<double> a = StateOf(world_, id), b = StateOf(restored, id);
    ASSERT_EQ(a.size(), b.size());
    for (size_t k = 0; k < a.size(); ++k) EXPECT_NEAR(b[k], a[k], 1e-6) << id << "[" << k << "]";
  }
  EXPECT_EQ(restored.fleet().Find("speed")->mode(), ControlMode::kSpeedHeading);
  EXPECT_EQ(restored.fleet().Find("bad")->status(), InstanceStatus::kFault);
}

TEST_F(CheckpointTest, TheForcingPhaseIsKeptNotRestartedAtTheCheckpoint) {
  // The speed plan's forcing phase counts from the goal's t0 (0.2 s), tau = tau0 + A cos(Omega
  // (t - t0)) + feedback: the same record with its t0 moved to the checkpoint's time gives
  // another torque, and the test above would see it (a check that the check can fail). (The
  // open-loop input is a function of absolute t, so its t0 does not matter.)
  FleetCheckpoint c = world_.Capture();
  for (auto& r : c.instances)
    if (r.id == "speed") r.plan_t0 = c.sim_time;
  FakeTransport t;
  World shifted(config_, t);
  shifted.Restore(c, 0.0);
  for (int i = 0; i < 100; ++i) {
    world_.Tick(kDt, 0.0);
    shifted.Tick(kDt, 0.0);
  }
  const std::vector<double> a = StateOf(world_, "speed"), b = StateOf(shifted, "speed");
  double worst = 0.0;
  for (size_t k = 0; k < a.size(); ++k) worst = std::max(worst, std::abs(a[k] - b[k]));
  EXPECT_GT(worst, 1e-3);
}

TEST_F(CheckpointTest, ADamagedOrNewerCheckpointIsRefusedWhole) {
  const std::string text = EncodeCheckpoint(world_.Capture());
  auto refused = [](const std::string& t, const std::string& names) {
    try {
      DecodeCheckpoint(t);
      ADD_FAILURE() << "accepted: " << t.substr(0, 80);
    } catch (const CheckpointError& e) {
      EXPECT_NE(std::string(e.what()).find(names), std::string::npos) << e.what();
    }
  };
  refused(text.substr(0, text.size() / 2), "not valid JSON");  // a torn write
  refused("", "not valid JSON");
  refused(R"({"format": "other", "version": 1})", "not a sleigh checkpoint");
  std::string newer = text;
  newer.replace(newer.find("\"version\":1"), 11, "\"version\":2");
  refused(newer, "version: 2 is newer than this sleighd reads (1)");
  std::string unknown = text;
  unknown.replace(unknown.find("\"held_torque\""), 13, "\"held_torqux\"");
  refused(unknown, "instances[0].held_torque: missing");
  std::string nan_state = text;
  nan_state.replace(nan_state.find("\"x\":[") + 5, 0, "null,");
  refused(nan_state, "instances[0].x[0]: must be a number");

  // Decodes, but does not fit the model: refused at restore, and nothing of it stays.
  FleetCheckpoint c = world_.Capture();
  c.instances[1].x.pop_back();
  FakeTransport t;
  World target(config_, t);
  try {
    target.Restore(c, 0.0);
    ADD_FAILURE() << "restored a state of the wrong size";
  } catch (const CheckpointError& e) {
    EXPECT_NE(std::string(e.what()).find("instances[1].x: has 4 entries, the model has 5"),
              std::string::npos)
        << e.what();
  }
  EXPECT_EQ(target.fleet().size(), 0u);
  EXPECT_TRUE(t.catalogue.empty());
  c = world_.Capture();
  c.instances[2].id = c.instances[0].id;
  EXPECT_THROW(target.Restore(c, 0.0), CheckpointError);
  c = world_.Capture();
  c.instances[0].params["mass"] = 1.0;
  EXPECT_THROW(target.Restore(c, 0.0), CheckpointError);
  EXPECT_EQ(target.fleet().size(), 0u);
}

class TempDir {
 public:
  TempDir() {
    char name[] = "/tmp/sleigh-state-test-XXXXXX";
    path_ = mkdtemp(name);
  }
  ~TempDir() { std::filesystem::remove_all(path_); }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

std::string Read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST_F(CheckpointTest, TheStateDirWritesWholeCheckpointsAndHasOneOwner) {
  const TempDir tmp;
  const std::string dir = tmp.path() + "/state";
  {
    StateDir state(dir);
    EXPECT_FALSE(state.Load().has_value());  // none yet
    // A second owner is refused while the first holds the lock.
    try {
      StateDir other(dir);
      ADD_FAILURE() << "two owners";
    } catch (const CheckpointError& e) {
      EXPECT_NE(std::string(e.what()).find("in use by another sleighd (pid " +
                                           std::to_string(getpid()) + ")"),
                std::string::npos)
          << e.what();
    }
    const FleetCheckpoint first = world_.Capture();
    state.Write(EncodeCheckpoint(first));
    // A write cut short leaves its temporary file; the checkpoint is still the last whole one.
    std::ofstream(state.checkpoint_path() + ".tmp") << "{\"format\": \"sleigh-chec";
    ASSERT_TRUE(state.Load().has_value());
    EXPECT_EQ(EncodeCheckpoint(*state.Load()), EncodeCheckpoint(first));
  }
  {
    StateDir state(dir);  // the lock went with the first owner
    EXPECT_FALSE(std::filesystem::exists(state.checkpoint_path() + ".tmp"));
    CheckpointWriter writer(state, [](const std::string& m) { ADD_FAILURE() << m; });
    Ticks(3);
    writer.Offer(world_.Capture());
    Ticks(3);
    const FleetCheckpoint last = world_.Capture();
    writer.Offer(last);
    writer.Stop();  // the last offer is written before Stop returns
    EXPECT_EQ(Read(state.checkpoint_path()), EncodeCheckpoint(last));
    EXPECT_GE(writer.stats().written, 1u);
    EXPECT_EQ(writer.stats().written + writer.stats().dropped, 2u);
    // Damage is reported with the file and the field.
    std::ofstream(state.checkpoint_path()) << "{\"format\": \"sleigh-checkpoint\", \"version\": 1}";
    try {
      state.Load();
      ADD_FAILURE() << "loaded a damaged checkpoint";
    } catch (const CheckpointError& e) {
      EXPECT_EQ(std::string(e.what()), state.checkpoint_path() + ": server: missing");
    }
  }
}

TEST(CheckpointConfig, StateDirIsRelativeToTheConfigAndThePeriodIsBounded) {
  EXPECT_EQ(ParseConfig(R"({"state_dir": "s", "fleet": []})", "/etc/sleigh").state_dir,
            "/etc/sleigh/s");
  EXPECT_EQ(
      ParseConfig(R"({"state_dir": "/var/s", "checkpoint_period": 0.5})", ".").checkpoint_period,
      0.5);
  for (const char* bad : {R"({"checkpoint_period": 2})", R"({"checkpoint_period": 0})"}) {
    try {
      ParseConfig(bad, ".");
      ADD_FAILURE() << bad;
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find("checkpoint_period: must be in [0.01, 1] s"),
                std::string::npos)
          << e.what();
    }
  }
}

TEST(CheckpointLoop, CheckpointsComeOncePerPeriodAndOnceAtStop) {
  ServerConfig config;
  config.fleet.push_back(Spec("a", "viscous"));
  FakeTransport transport;  // touched by the loop thread only, read after it ended
  ServerLoop loop(config, transport);
  loop.world().SpawnFleet(0.0);
  std::mutex mu;
  std::vector<FleetCheckpoint> got;
  loop.SetCheckpointSink(0.05, [&](FleetCheckpoint c) {
    std::lock_guard<std::mutex> lock(mu);
    got.push_back(std::move(c));
  });
  std::thread sim([&] { loop.Run(); });
  std::this_thread::sleep_for(300ms);
  loop.Stop();
  sim.join();
  std::lock_guard<std::mutex> lock(mu);
  // The first in Run's first pass (after its first tick), then one per 50 ms, then the last at
  // stop (the count is bounded below only: a loaded machine runs late, never early).
  ASSERT_GE(got.size(), 3u);
  EXPECT_LE(got.front().tick, 1u);
  for (size_t i = 1; i < got.size(); ++i) EXPECT_GE(got[i].tick, got[i - 1].tick);
  EXPECT_GT(got.back().tick, 0u);
  EXPECT_EQ(got.back().tick, loop.world().tick());
  EXPECT_EQ(got.back().instances.size(), 1u);
  EXPECT_EQ(got.back().rate_hz, 100.0);
  EXPECT_EQ(got.back().time_mode, protocol::TimeMode::kRealtime);
}

}  // namespace
}  // namespace sleigh::server
