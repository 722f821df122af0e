// Command latency benchmark (JSON on stdout; run by tests/bench/run_latency.sh, not by ctest).
//
// From a torque write in this process to the first state received here that reflects it, with
// sleighd (100 Hz, real time) in another process. One steady clock times both ends: this
// process writes (TorqueWriter::Send) and receives (the instance's state stream). A state
// reflects command k when its tau equals tau_k: State.tau is the torque acting at the state's t,
// and every command has its own value (tau_k = kTauBase + k kTauStep, exact in a double and
// through the wire), so an earlier command's state cannot be taken for a later one. Only one
// command is outstanding at a time; commands are spaced by a random gap (fixed seed) so that
// they land at every phase of the tick.
//
// Expected floor: a command applies from the next tick (server_loop.h), so it waits on average
// half a period (up to a whole one) for that tick, then the tick steps every instance before this
// one is published, then one DDS hop back. Reported beside the measurement: half a tick plus
// ddsperf's one-way median (p50 floor), a whole tick plus ddsperf's one-way p99 (p99 floor).
// ddsperf ping/pong runs in the same benchmark run on the same domain for the transport alone.
//
// Modes: "realtime" only. A lockstep mode (an external controller answering every tick, the
// world waiting for it) slots in as another Mode with its own Measure* function; the
// command/answer matching by tau and the JSON layout stay the same.
//
//   sleigh-latency-bench --domain D [--sleighd PATH] [--commands 2000] [--background 0] [--warmup
//   2] [--seed 1]
#include <sys/sysinfo.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <map>
#include <optional>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "dds_bench.h"
#include "process.h"
#include "sleigh/client/client.h"

namespace {

using namespace std::chrono_literals;
using nlohmann::json;
using sleigh::testing::Bin;
using sleigh::testing::Process;
using sleigh::testing::TempFile;
using Clock = std::chrono::steady_clock;

enum class Mode { kRealtime };

struct Options {
  int domain = 0;
  std::string sleighd = Bin("sleighd");  // --sleighd: another build, for before/after runs
  // --security PROJ: DDS Security on, with the identities PROJ/identities/srv (server role) for
  // sleighd and PROJ/identities/bench (admin) for this process (security/sleigh-security.sh).
  std::string security;
  int commands = 2000;  // the p99 is the 20th worst: fewer makes it one noisy sample
  int background = 0;   // viscous instances stepped beside the measured one (server load)
  double warmup = 2.0;  // [s]
  unsigned seed = 1;
  Mode mode = Mode::kRealtime;
};

constexpr double kRateHz = 100.0;
constexpr double kTauBase = 0.25;          // [N m], far below the default torque limit (100 N m)
constexpr double kTauStep = 1.0 / 1024.0;  // [N m], a power of two: every tau_k is exact
const char* const kId = "lat";
// [ms] allowance for the fastest way in and out when counting commands that missed a tick:
// ddsperf's round trip here is 0.1-0.2 ms at the median, so 0.5 ms only counts real misses.
constexpr double kInSlackMs = 0.5;

double Ms(Clock::duration d) { return std::chrono::duration<double, std::milli>(d).count(); }

// Server ticks skipped before a tick, from the Clock topic (tick -> missed_ticks so far): the
// grid index of a state is seq + missed(seq).
using MissedByTick = std::map<uint64_t, uint64_t>;

// Missed ticks counted up to tick seq, when the Clock samples seen pin it down: seq's own, or
// the last one before and the first one after agreeing. nullopt when a skip may lie between
// them (the reader missed that tick's Clock); such a state is left out of the split.
std::optional<uint64_t> MissedAt(const MissedByTick& m, uint64_t seq) {
  const auto after = m.lower_bound(seq);
  if (after != m.end() && after->first == seq) return after->second;
  if (after == m.begin() || after == m.end()) return std::nullopt;
  const auto before = std::prev(after);
  if (before->second == after->second) return before->second;
  return std::nullopt;
}

struct Arrival {
  uint64_t seq;
  Clock::time_point at;
};
struct Answer {
  Clock::time_point written;
  uint64_t seq;  // of the answering state
  Clock::time_point at;
};

// Splits the latency into the wait for a tick and the way out, without a clock in sleighd:
// the server's ticks lie on a fixed grid (seq * period from its start), so arrival(seq) -
// seq * period is the grid origin plus that state's way out (step, dds_write, one hop, this
// process's wake-up). Its minimum over the run is the origin plus the fastest way out; the
// excess over that minimum is each state's "out" delay. A command written at w is due at the
// first grid tick after it; the wait from w to that tick's fastest arrival is at most a period
// plus the fastest round trip (the answering tick is the next one that ran after the command
// was in). A wait of more than a period plus kInSlackMs means the command missed a tick on its
// way in (DDS receive in sleighd, the listener, the wake of the loop).
json Decompose(const std::vector<Arrival>& arrivals, const std::vector<Answer>& answers,
               const MissedByTick& missed_by_tick) {
  json d;
  const double period_ms = 1e3 / kRateHz;
  // Grid index of each state the split can place: seq + missed ticks up to it.
  std::vector<std::pair<const Arrival*, double>> placed;
  for (const Arrival& a : arrivals)
    if (auto m = MissedAt(missed_by_tick, a.seq))
      placed.emplace_back(&a, static_cast<double>(a.seq + *m));
  if (placed.empty() || answers.empty()) return d;
  const Clock::time_point epoch = placed.front().first->at;
  const double first = placed.front().second;
  auto grid_ms = [&](double index, Clock::time_point at) {
    return Ms(at - epoch) - (index - first) * period_ms;
  };
  double origin = grid_ms(first, epoch);
  for (const auto& [a, index] : placed) origin = std::min(origin, grid_ms(index, a->at));
  std::vector<double> out_ms;
  for (const auto& [a, index] : placed) out_ms.push_back(grid_ms(index, a->at) - origin);
  int missed = 0, unplaced = 0;
  std::vector<double> answered_out_ms, tick_wait_ms;
  for (const Answer& a : answers) {
    const auto m = MissedAt(missed_by_tick, a.seq);
    if (!m) {
      ++unplaced;
      continue;
    }
    const double index = static_cast<double>(a.seq + *m);
    // The answering tick's fastest arrival and the write, on the same axis.
    const double tick_at = (index - first) * period_ms + origin;
    const double written = Ms(a.written - epoch);
    tick_wait_ms.push_back(tick_at - written);
    if (tick_at - written > period_ms + kInSlackMs) ++missed;
    answered_out_ms.push_back(grid_ms(index, a.at) - origin);
  }
  d["state_out_delay_p50_ms"] = sleigh::bench::Percentile(out_ms, 0.5);
  d["state_out_delay_p99_ms"] = sleigh::bench::Percentile(out_ms, 0.99);
  d["state_out_delay_max_ms"] = sleigh::bench::Percentile(out_ms, 1.0);
  d["answer_out_delay_p99_ms"] = sleigh::bench::Percentile(answered_out_ms, 0.99);
  d["answer_tick_wait_p99_ms"] = sleigh::bench::Percentile(tick_wait_ms, 0.99);
  d["commands_that_missed_a_tick"] = missed;
  d["states"] = arrivals.size();
  d["states_left_out"] = arrivals.size() - placed.size();  // their tick's missed count unknown
  d["answers_left_out"] = unplaced;
  d["server_missed_ticks_while_timing"] =
      missed_by_tick.empty() ? 0 : missed_by_tick.rbegin()->second - missed_by_tick.begin()->second;
  return d;
}

// Sends `o.commands` torques and times each one to the first state that carries it.
json MeasureRealtime(sleigh::client::Client& client, const Options& o) {
  auto states = client.SubscribeState(kId, 8);
  auto torque = client.MakeTorqueWriter(kId, 1.0);
  auto clock = client.SubscribeClock(256);  // 2.56 s of ticks: none lost while this thread sleeps
  MissedByTick missed_by_tick;
  auto read_clock = [&] {
    while (auto c = clock->Next(0ms)) missed_by_tick[c->tick] = c->missed_ticks;
  };
  // The stream must be live before the first timed command.
  const auto warm_end = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                           std::chrono::duration<double>(o.warmup));
  int warm_states = 0;
  while (Clock::now() < warm_end) {
    torque->AssertAlive();
    if (states->Next(10ms)) ++warm_states;
  }
  if (warm_states == 0)
    throw std::runtime_error("no state of the measured instance during the warm-up");

  std::mt19937 rng(o.seed);
  // Gap between a reply and the next command [ms]: uniform over two periods, so the write
  // falls at a uniformly random phase of the tick.
  std::uniform_real_distribution<double> gap_ms(0.0, 2000.0 / kRateHz);
  std::vector<double> latency_ms;
  std::vector<double> ticks_waited;
  std::vector<Arrival> arrivals;  // every state of the instance seen while timing
  std::vector<Answer> answers;    // the write and the answering state of each command
  int lost = 0;
  for (int k = 1; k <= o.commands; ++k) {
    std::this_thread::sleep_for(std::chrono::duration<double, std::milli>(gap_ms(rng)));
    while (states->Next(0ms)) {
    }  // states of the previous command, not timed
    read_clock();
    const double tau = kTauBase + kTauStep * k;
    const auto t_write = Clock::now();
    torque->Send(tau);
    uint64_t first_seq = 0;
    bool got = false;
    while (Clock::now() - t_write < 1s) {
      auto s = states->Next(20ms);
      if (!s) continue;
      read_clock();
      const auto t_arrival = Clock::now();
      arrivals.push_back({s->seq, t_arrival});
      if (first_seq == 0) first_seq = s->seq;
      if (s->tau == tau) {  // exact: the server holds the commanded double unchanged
        latency_ms.push_back(Ms(t_arrival - t_write));
        answers.push_back({t_write, s->seq, t_arrival});
        ticks_waited.push_back(static_cast<double>(s->seq - first_seq));
        got = true;
        break;
      }
    }
    if (!got) ++lost;
  }
  json r;
  r["mode"] = "realtime";
  r["commands"] = o.commands;
  r["answered"] = latency_ms.size();
  r["unanswered_within_1s"] = lost;
  r["latency_p50_ms"] = sleigh::bench::Percentile(latency_ms, 0.5);
  r["latency_p90_ms"] = sleigh::bench::Percentile(latency_ms, 0.9);
  r["latency_p99_ms"] = sleigh::bench::Percentile(latency_ms, 0.99);
  r["latency_max_ms"] = sleigh::bench::Percentile(latency_ms, 1.0);
  double mean = 0.0;
  for (double v : latency_ms) mean += v;
  r["latency_mean_ms"] = latency_ms.empty() ? 0.0 : mean / static_cast<double>(latency_ms.size());
  // Ticks between the first state seen after the write and the answering one: 0 or 1 when the
  // command applies at the next tick.
  r["ticks_waited_max"] = sleigh::bench::Percentile(ticks_waited, 1.0);
  r["decomposition"] = Decompose(arrivals, answers, missed_by_tick);
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i], v = argv[i + 1];
    if (a == "--domain")
      o.domain = std::stoi(v);
    else if (a == "--sleighd")
      o.sleighd = v;
    else if (a == "--security")
      o.security = v;
    else if (a == "--commands")
      o.commands = std::stoi(v);
    else if (a == "--background")
      o.background = std::stoi(v);
    else if (a == "--warmup")
      o.warmup = std::stod(v);
    else if (a == "--seed")
      o.seed = static_cast<unsigned>(std::stoul(v));
    else if (a == "--mode" && v == "realtime")
      o.mode = Mode::kRealtime;
    else {
      std::fprintf(stderr, "unknown option %s %s\n", a.c_str(), v.c_str());
      return 2;
    }
  }
  try {
    const json load_before = sleigh::bench::LoadAverage();
    // The measured instance has no goal (external torque); the background fleet, if any, runs
    // the fleet benchmark's open-loop input and is published like it.
    json fleet = json::array();
    for (int i = 0; i < o.background; ++i)
      fleet.push_back({{"id", "v" + std::to_string(i)},
                       {"model", "viscous"},
                       {"goal", "periodic:A=2,Omega=1"}});
    fleet.push_back({{"id", kId}, {"model", "viscous"}});
    TempFile config(json{
        {"name", "latency"}, {"rate_hz", kRateHz}, {"capacity", o.background + 1}, {"fleet", fleet}}
                        .dump());
    std::vector<std::string> argv_server{
        o.sleighd,     "--config", config.path(), "--domain", std::to_string(o.domain),
        "--log-level", "warn"};
    if (!o.security.empty())
      argv_server.insert(argv_server.end(), {"--security", o.security + "/identities/srv"});
    Process server(argv_server);
    sleigh::client::ClientOptions co;
    co.domain = o.domain;
    co.security_dir = o.security.empty() ? "" : o.security + "/identities/bench";
    co.timeout = 30s;
    sleigh::client::Client client(co);
    client.List();

    json out;
    out["benchmark"] = "command_latency";
    out["cpus"] = get_nprocs();
    out["sleighd"] = o.sleighd;
    out["security"] = !o.security.empty();
    out["rate_hz"] = kRateHz;
    out["background_instances"] = o.background;
    out["seed"] = o.seed;
    out["loadavg_before"] = load_before;
    const json m = MeasureRealtime(client, o);
    out["measured"] = m;
    if (auto info = client.Server(2s)) {
      out["server_missed_ticks"] = info->missed_ticks;
      out["server_lateness_p99_ms"] = info->lateness_p99 * 1e3;
    }
    // The transport alone, same domain, same run, while sleighd still ticks: ddsperf at the
    // command rate with a sample about the size of a TorqueCommand.
    const json ping = sleigh::bench::DdsPerfPing(o.domain, 10.0, 100, 64);
    out["ddsperf_ping"] = ping;
    const double tick_ms = 1e3 / kRateHz;
    const double one_way_p50 = ping["rtt_p50_ms"].get<double>() / 2;
    const double one_way_p99 = ping["rtt_p99_ms"].get<double>() / 2;
    out["expected_floor_p50_ms"] = tick_ms / 2 + one_way_p50;
    out["expected_floor_p99_ms"] = 0.99 * tick_ms + one_way_p99;
    out["goal_p99_ms"] = tick_ms + 1.0;
    out["goal_met"] = m["latency_p99_ms"].get<double>() <= tick_ms + 1.0;
    out["loadavg_after"] = sleigh::bench::LoadAverage();
    std::fprintf(stderr,
                 "latency p50 %.2f ms p99 %.2f ms (floor %.2f / %.2f ms); ddsperf rtt p50 %.3f p99 "
                 "%.3f ms\n",
                 m["latency_p50_ms"].get<double>(), m["latency_p99_ms"].get<double>(),
                 out["expected_floor_p50_ms"].get<double>(),
                 out["expected_floor_p99_ms"].get<double>(), ping["rtt_p50_ms"].get<double>(),
                 ping["rtt_p99_ms"].get<double>());
    std::printf("%s\n", out.dump(2).c_str());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "sleigh-latency-bench: %s\n", e.what());
    return 1;
  }
}
