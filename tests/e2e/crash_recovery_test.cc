// Crash recovery end to end: a real sleighd with a state directory runs a fleet while a client
// spawns, kills, sets goals and holds torques at random; the server is killed with SIGKILL at a
// random moment and started again on the same state directory. Then:
//   * every instance acknowledged more than one checkpoint period (plus kWriteAllowance) before
//     the kill is back, with the mode of its last such command (or of a later one, which may or
//     may not have made the checkpoint); no instance whose kill was acknowledged that early
//     returns; nothing returns that was never spawned;
//   * the restored simulated time is at most one period (plus the allowance) behind the last
//     state published before the kill, and never ahead of it;
//   * an instance whose torque is a function of (t, x) alone (open loop, free, a held request
//     torque) continues on the trajectory it was on: its first states after the restart equal,
//     within 1e-4, the states it published at the same simulated times before the kill;
//   * recovery time (SIGKILL to a state from the restarted server for every instance that must
//     be back) is printed as "recovery_time_s <seconds>" for tests/e2e/crash_recovery_loop.sh.
// Cycles per run: SLEIGH_CRASH_CYCLES (default 2); each restarted server is killed again in the
// next cycle. The seed is printed (SLEIGH_CRASH_SEED repeats a run).
#include <gtest/gtest.h>

#include <signal.h>
#include <stdlib.h>

#include <atomic>
#include <cmath>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <random>
#include <regex>
#include <set>
#include <thread>

#include "e2e_support.h"

namespace sleigh::testing {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;
using protocol::ControlMode;

constexpr double kPeriod = 1.0;  // [s] the server's checkpoint_period (its default)
// [s] encoding and writing one checkpoint of this fleet takes about a millisecond (README); the
// allowance is for a loaded machine, on which the writer thread may start late.
constexpr double kWriteAllowance = 0.25;
constexpr double kDt = 0.01;  // [s] one tick at 100 Hz, rtf 1
const std::string kName = "crash";

double Seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

// One command of the churn on one id, and what mode it leaves the instance in.
struct Op {
  enum Kind { kSpawn, kKill, kGoal, kTorque } kind;
  ControlMode mode = ControlMode::kNone;  // after the command (spawn, goal, torque)
  bool deterministic = false;             // its torque is a function of (t, x) alone
  Clock::time_point sent;
  std::optional<Clock::time_point> acked;  // replied OK
  bool rejected = false;                   // replied with an error: changed nothing
};

struct Seen {
  Clock::time_point arrived;
  double t;
  std::vector<double> x;
  ControlMode mode;
};

// Every state the observer's client receives, by id, with the time it arrived.
class StateLog {
 public:
  void Add(const protocol::State& s) {
    std::lock_guard<std::mutex> lock(mu_);
    log_[s.id].push_back({Clock::now(), s.t, s.x, s.mode});
    if (log_[s.id].back().arrived > cutoff_) first_.emplace(s.id, log_[s.id].back());
  }
  std::map<std::string, std::vector<Seen>> Copy() {
    std::lock_guard<std::mutex> lock(mu_);
    return log_;
  }
  // From now on the first state of each id arriving after `cutoff` is kept apart.
  void SetCutoff(Clock::time_point cutoff) {
    std::lock_guard<std::mutex> lock(mu_);
    cutoff_ = cutoff;
    first_.clear();
  }
  std::map<std::string, Seen> First() {
    std::lock_guard<std::mutex> lock(mu_);
    return first_;
  }

 private:
  std::mutex mu_;
  std::map<std::string, std::vector<Seen>> log_;
  Clock::time_point cutoff_ = Clock::time_point::max();
  std::map<std::string, Seen> first_;
};

class CrashRecovery : public ::testing::Test {
 protected:
  void SetUp() override {
    char name[] = "/tmp/sleigh-crash-XXXXXX";
    dir_ = mkdtemp(name);
    const char* seed = getenv("SLEIGH_CRASH_SEED");
    seed_ = seed != nullptr ? std::stoul(seed) : std::random_device{}();
    std::printf("seed %u (SLEIGH_CRASH_SEED repeats it)\n", seed_);
    rng_.seed(seed_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  std::string Config() const {
    // The first start spawns this fleet; every restart restores the checkpoint instead.
    return R"({"name": ")" + kName + R"(", "rate_hz": 100, "state_dir": ")" + dir_ + R"(/state",
      "fleet": [{"id": "base-open", "model": "viscous", "goal": "periodic:A=1.5,Omega=2"},
                {"id": "base-speed", "model": "viscous", "goal": "speed:v=0.2"},
                {"id": "base-free", "model": "chaplygin", "init": {"u": 0.2, "omega": 0.1}}]})";
  }

  double Uniform(double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng_);
  }

  // One churn command; records it with its outcome.
  void Churn(client::Client& c, int cycle, int n) {
    std::vector<std::string> live;
    {
      std::lock_guard<std::mutex> lock(mu_);
      for (const auto& [id, ops] : ops_)
        if (ops.back().kind != Op::kKill) live.push_back(id);
    }
    const double pick = Uniform(0.0, 1.0);
    Op op{};
    std::string id;
    std::function<void()> call;
    if (live.size() < 4 || (pick < 0.4 && live.size() < 20)) {
      id = "c" + std::to_string(cycle) + "-" + std::to_string(n);
      client::SpawnOptions s;
      s.id = id;
      s.server = kName;
      const double kind = Uniform(0.0, 1.0);
      if (kind < 0.45) {
        s.model = "viscous";
        s.goal = control::PeriodicGoal{{Uniform(0.5, 2.0), Uniform(1.0, 3.0)}};
        op.mode = ControlMode::kPeriodic;
        op.deterministic = true;
      } else if (kind < 0.7) {
        s.model = "viscous";
        s.goal = control::SpeedHeadingGoal{Uniform(0.1, 0.3)};
        op.mode = ControlMode::kSpeedHeading;
      } else {
        s.model = "chaplygin";
        s.init = {{"u", Uniform(-0.5, 0.5)}, {"omega", Uniform(-0.5, 0.5)}};
        op.mode = ControlMode::kNone;
        op.deterministic = true;
      }
      op.kind = Op::kSpawn;
      call = [&c, s] { c.Spawn(s); };
    } else {
      id = live[std::uniform_int_distribution<size_t>(0, live.size() - 1)(rng_)];
      std::string model;
      {
        std::lock_guard<std::mutex> lock(mu_);
        model = models_[id];
      }
      if (pick < 0.6) {
        op.kind = Op::kKill;
        call = [&c, id] { c.Kill(id); };
      } else if (model != "viscous" || pick < 0.8) {
        op.kind = Op::kGoal;
        if (model == "viscous" && Uniform(0.0, 1.0) < 0.7) {
          const control::Goal g = control::PeriodicGoal{{Uniform(0.5, 2.0), Uniform(1.0, 3.0)}};
          op.mode = ControlMode::kPeriodic;
          call = [&c, id, g] { c.SetGoal(id, g); };
        } else {
          op.mode = ControlMode::kNone;
          call = [&c, id] { c.SetGoal(id, control::NoGoal{}); };
        }
        op.deterministic = true;
      } else {
        op.kind = Op::kTorque;
        op.mode = ControlMode::kExternal;
        op.deterministic = true;
        const double tau = Uniform(-0.5, 0.5);
        call = [&c, id, tau] { c.Torque(id, tau); };
      }
    }
    op.sent = Clock::now();
    {
      std::lock_guard<std::mutex> lock(mu_);
      if (op.kind == Op::kSpawn)
        models_[id] = op.mode == ControlMode::kNone ? "chaplygin" : "viscous";
      ops_[id].push_back(op);
    }
    std::optional<Clock::time_point> acked;
    bool rejected = false;
    try {
      call();
      acked = Clock::now();
    } catch (const client::RequestError& e) {
      rejected =
          e.code() != protocol::ErrorCode::kTimeout;  // a timeout may or may not have applied
    } catch (const std::exception&) {
    }
    std::lock_guard<std::mutex> lock(mu_);
    ops_[id].back().acked = acked;
    ops_[id].back().rejected = rejected;
    if (rejected) ops_[id].pop_back();
    if (ops_[id].empty()) ops_.erase(id);
  }

  std::string dir_;
  unsigned seed_ = 0;
  std::mt19937 rng_;
  std::mutex mu_;
  std::map<std::string, std::vector<Op>> ops_;  // by id, in order
  std::map<std::string, std::string> models_;
};

TEST_F(CrashRecovery, AKilledServerLosesNoInstance) {
  const char* cycles_env = getenv("SLEIGH_CRASH_CYCLES");
  const int cycles = cycles_env != nullptr ? std::atoi(cycles_env) : 2;
  StateLog states;
  client::ClientOptions observer_options = TestClientOptions();
  observer_options.server = kName;
  client::Client observer(observer_options);
  client::Subscription recorder(observer.SubscribeState("", 64),
                                std::function<void(const protocol::State&)>(
                                    [&](const protocol::State& s) { states.Add(s); }));

  auto server = std::make_unique<Sleighd>(Config());
  {
    const auto ready = Clock::now();
    std::lock_guard<std::mutex> lock(mu_);
    ops_["base-open"] = {{Op::kSpawn, ControlMode::kPeriodic, true, ready, ready}};
    ops_["base-speed"] = {{Op::kSpawn, ControlMode::kSpeedHeading, false, ready, ready}};
    ops_["base-free"] = {{Op::kSpawn, ControlMode::kNone, true, ready, ready}};
    models_ = {{"base-open", "viscous"}, {"base-speed", "viscous"}, {"base-free", "chaplygin"}};
  }
  for (int cycle = 1; cycle <= cycles; ++cycle) {
    SCOPED_TRACE("cycle " + std::to_string(cycle) + ", seed " + std::to_string(seed_));
    // Churn from another thread; the kill comes at a random moment of it.
    std::atomic<bool> stop{false};
    const double run_for = Uniform(1.5, 4.0);
    std::thread churn([&] {
      client::ClientOptions o = TestClientOptions();
      o.server = kName;
      o.timeout = 1s;
      client::Client c(o);
      for (int n = 0; !stop; ++n) {
        Churn(c, cycle, n);
        std::this_thread::sleep_for(
            std::chrono::milliseconds(static_cast<int>(Uniform(20.0, 120.0))));
      }
    });
    std::this_thread::sleep_for(std::chrono::duration<double>(run_for));
    const auto kill_at = Clock::now();
    server->process().Signal(SIGKILL);
    ASSERT_EQ(server->process().Wait(5s), 128 + SIGKILL);
    stop = true;
    churn.join();
    const auto before_restart = states.Copy();
    double last_sim = 0.0;  // the newest state published before the kill
    for (const auto& [id, seen] : before_restart)
      for (const auto& s : seen)
        if (s.arrived <= kill_at) last_sim = std::max(last_sim, s.t);

    // States in flight from the killed server are delivered within this after the kill; the
    // restarted one takes longer than this to start DDS, so what arrives later is its own.
    const auto restart_at = Clock::now();
    states.SetCutoff(restart_at + 50ms);
    server = std::make_unique<Sleighd>(Config());
    const auto horizon = kill_at - std::chrono::duration_cast<Clock::duration>(
                                       std::chrono::duration<double>(kPeriod + kWriteAllowance));

    // What must be back, what must not, and the modes each may be in.
    std::set<std::string> must, must_not, may;
    std::map<std::string, std::set<ControlMode>> modes;
    std::map<std::string, bool> deterministic;  // every mode it may be in is (t, x)-determined
    {
      std::lock_guard<std::mutex> lock(mu_);
      for (const auto& [id, ops] : ops_) {
        int certain = -1;  // the last command acknowledged before the horizon
        for (size_t i = 0; i < ops.size(); ++i)
          if (ops[i].acked && *ops[i].acked < horizon) certain = static_cast<int>(i);
        bool uncertain_kill = false;
        std::set<ControlMode> m;
        bool det = true;
        if (certain >= 0 && ops[certain].kind != Op::kKill) {
          m.insert(ops[certain].mode);
          det = det && ops[certain].deterministic;
        }
        // The trajectory is comparable only when no command changed the torque law after the
        // checkpoint: the last command was acknowledged before the horizon.
        det = det && certain == static_cast<int>(ops.size()) - 1;
        for (size_t i = certain + 1; i < ops.size(); ++i) {
          if (ops[i].kind == Op::kKill)
            uncertain_kill = true;
          else {
            m.insert(ops[i].mode);
            det = det && ops[i].deterministic;
          }
        }
        if (certain >= 0 && ops[certain].kind == Op::kKill)
          must_not.insert(id);
        else if (certain >= 0 && !uncertain_kill)
          must.insert(id);
        else
          may.insert(id);
        modes[id] = m;
        deterministic[id] = det;
      }
    }

    // Every instance that must be back publishes a state from the restarted server.
    std::map<std::string, Seen> first;  // the first state after the restart, by id
    double recovery = -1.0;
    const auto wait_end = Clock::now() + 10s;
    while (Clock::now() < wait_end) {
      first = states.First();
      bool all = true;
      Clock::time_point last_arrival = restart_at;
      for (const auto& id : must) {
        const auto it = first.find(id);
        if (it == first.end())
          all = false;
        else
          last_arrival = std::max(last_arrival, it->second.arrived);
      }
      if (all) {
        recovery = Seconds(last_arrival - kill_at);
        break;
      }
      std::this_thread::sleep_for(10ms);
    }
    ASSERT_GE(recovery, 0.0) << "not every instance came back within 10 s; the log: "
                             << server->process().err();
    std::printf("recovery_time_s %.3f (cycle %d, %zu instances must be back, %zu may)\n", recovery,
                cycle, must.size(), may.size());

    // The restored fleet, from the server itself.
    const std::vector<std::string> listed = observer.List();
    const std::set<std::string> fleet(listed.begin(), listed.end());
    for (const auto& id : must) EXPECT_EQ(fleet.count(id), 1u) << id << " is missing";
    for (const auto& id : must_not)
      EXPECT_EQ(fleet.count(id), 0u) << id << " was killed and came back";
    for (const auto& id : fleet) EXPECT_EQ(modes.count(id), 1u) << id << " was never spawned";

    // The restored simulated time, from the server's log line.
    const std::string log = server->process().err();
    std::smatch m;
    ASSERT_TRUE(std::regex_search(
        log, m, std::regex(R"(restored (\d+) instances from .* at t = ([-0-9.e+]+) s)")))
        << log;
    const double restored_t = std::stod(m[2].str());
    EXPECT_LE(restored_t, last_sim + kDt + 1e-9);
    EXPECT_GE(restored_t, last_sim - (kPeriod + kWriteAllowance) - kDt)
        << "the checkpoint is older than a period";

    // Modes, and the trajectories of the (t, x)-determined instances.
    int compared = 0;
    for (const auto& [id, s] : first) {
      if (fleet.count(id) == 0) continue;
      EXPECT_EQ(modes[id].count(s.mode), 1u)
          << id << " came back in mode " << protocol::ToString(s.mode);
      EXPECT_GE(s.t, restored_t - 1e-9) << id;
      if (!deterministic[id]) continue;
      // Every state after the restart at a simulated time that was also published before it.
      const auto after_restart = states.Copy();
      for (const auto& after : after_restart.at(id)) {
        if (after.arrived < s.arrived) continue;
        for (const auto& before : before_restart.at(id)) {
          if (before.arrived > kill_at || std::abs(before.t - after.t) > 0.25 * kDt) continue;
          ASSERT_EQ(before.x.size(), after.x.size());
          for (size_t k = 0; k < before.x.size(); ++k)
            EXPECT_NEAR(after.x[k], before.x[k], 1e-4)
                << id << " x[" << k << "] at t = " << after.t;
          ++compared;
        }
      }
    }
    std::printf("compared %d restored states with the states before the kill\n", compared);

    // What the restarted server holds is what the next cycle starts from.
    std::lock_guard<std::mutex> lock(mu_);
    for (auto it = ops_.begin(); it != ops_.end();) {
      if (fleet.count(it->first) == 0) {
        it = ops_.erase(it);
        continue;
      }
      const ControlMode now =
          first.count(it->first) ? first.at(it->first).mode : *modes[it->first].begin();
      const bool det = deterministic[it->first];
      const auto ready = Clock::now();
      it->second = {{Op::kSpawn, now, det, ready, ready}};
      ++it;
    }
  }
}

}  // namespace
}  // namespace sleigh::testing
