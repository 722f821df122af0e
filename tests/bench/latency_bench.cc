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
//   sleigh-latency-bench --domain D [--sleighd PATH] [--commands 500] [--background 0] [--warmup 2] [--seed 1]
#include <sys/sysinfo.h>

#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdio>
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
  int commands = 500;
  int background = 0;    // viscous instances stepped beside the measured one (server load)
  double warmup = 2.0;   // [s]
  unsigned seed = 1;
  Mode mode = Mode::kRealtime;
};

constexpr double kRateHz = 100.0;
constexpr double kTauBase = 0.25;   // [N m], far below the default torque limit (100 N m)
constexpr double kTauStep = 1.0 / 1024.0;  // [N m], a power of two: every tau_k is exact
const char* const kId = "lat";

double Ms(Clock::duration d) { return std::chrono::duration<double, std::milli>(d).count(); }

// Sends `o.commands` torques and times each one to the first state that carries it.
json MeasureRealtime(sleigh::client::Client& client, const Options& o) {
  auto states = client.SubscribeState(kId, 8);
  auto torque = client.MakeTorqueWriter(kId, 1.0);
  // The stream must be live before the first timed command.
  const auto warm_end = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(o.warmup));
  int warm_states = 0;
  while (Clock::now() < warm_end) {
    torque->AssertAlive();
    if (states->Next(10ms)) ++warm_states;
  }
  if (warm_states == 0) throw std::runtime_error("no state of the measured instance during the warm-up");

  std::mt19937 rng(o.seed);
  // Gap between a reply and the next command [ms]: uniform over two periods, so the write
  // falls at a uniformly random phase of the tick.
  std::uniform_real_distribution<double> gap_ms(0.0, 2000.0 / kRateHz);
  std::vector<double> latency_ms;
  std::vector<double> ticks_waited;
  int lost = 0;
  for (int k = 1; k <= o.commands; ++k) {
    std::this_thread::sleep_for(std::chrono::duration<double, std::milli>(gap_ms(rng)));
    while (states->Next(0ms)) {}  // states of the previous command, not timed
    const double tau = kTauBase + kTauStep * k;
    const auto t_write = Clock::now();
    torque->Send(tau);
    uint64_t first_seq = 0;
    bool got = false;
    while (Clock::now() - t_write < 1s) {
      auto s = states->Next(20ms);
      if (!s) continue;
      if (first_seq == 0) first_seq = s->seq;
      if (s->tau == tau) {  // exact: the server holds the commanded double unchanged
        latency_ms.push_back(Ms(Clock::now() - t_write));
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
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i], v = argv[i + 1];
    if (a == "--domain") o.domain = std::stoi(v);
    else if (a == "--sleighd") o.sleighd = v;
    else if (a == "--commands") o.commands = std::stoi(v);
    else if (a == "--background") o.background = std::stoi(v);
    else if (a == "--warmup") o.warmup = std::stod(v);
    else if (a == "--seed") o.seed = static_cast<unsigned>(std::stoul(v));
    else if (a == "--mode" && v == "realtime") o.mode = Mode::kRealtime;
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
      fleet.push_back({{"id", "v" + std::to_string(i)}, {"model", "viscous"}, {"goal", "periodic:A=2,Omega=1"}});
    fleet.push_back({{"id", kId}, {"model", "viscous"}});
    TempFile config(
        json{{"name", "latency"}, {"rate_hz", kRateHz}, {"capacity", o.background + 1}, {"fleet", fleet}}.dump());
    Process server({o.sleighd, "--config", config.path(), "--domain", std::to_string(o.domain), "--log-level", "warn"});
    sleigh::client::ClientOptions co;
    co.domain = o.domain;
    co.timeout = 30s;
    sleigh::client::Client client(co);
    client.List();

    json out;
    out["benchmark"] = "command_latency";
    out["cpus"] = get_nprocs();
    out["sleighd"] = o.sleighd;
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
    std::fprintf(stderr, "latency p50 %.2f ms p99 %.2f ms (floor %.2f / %.2f ms); ddsperf rtt p50 %.3f p99 %.3f ms\n",
                 m["latency_p50_ms"].get<double>(), m["latency_p99_ms"].get<double>(),
                 out["expected_floor_p50_ms"].get<double>(), out["expected_floor_p99_ms"].get<double>(),
                 ping["rtt_p50_ms"].get<double>(), ping["rtt_p99_ms"].get<double>());
    std::printf("%s\n", out.dump(2).c_str());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "sleigh-latency-bench: %s\n", e.what());
    return 1;
  }
}
