// Fleet benchmark (JSON on stdout; run by tests/bench/run_fleet.sh, not by ctest).
//
// For N viscous instances (open-loop periodic input) stepped at 100 Hz by a real sleighd
// process, with every state published, this process subscribes to all of them and measures,
// over a window of W seconds after a warm-up:
//   missed_fraction   skipped tick deadlines / (executed + skipped)   (from sleigh/clock)
//   lateness p50/p99  tick start after its deadline                   (from sleigh/servers)
//   received_fraction states received / (N x executed ticks)          (by seq, in this process)
// N doubles from --start until a run misses >= 1 % of its ticks, then bisects; the answer is
// the largest N with < 1 % missed ticks. As a transport baseline, ddsperf runs the same
// pattern (best-effort, bursts of N samples of the state's size at 100 Hz) and, reliable, as
// fast as it can; the fleet's delivered state rate is reported as ratios to both.
//
// With --sweep 1 (default) it also measures ddsperf's reliable throughput with 64-byte samples
// and batches of 10..1000 of them, for the batched fleet-state topic decision (README).
//
//   sleigh-fleet-bench --domain D [--sleighd PATH] [--start 50] [--max 6400] [--window 10]
//   [--warmup 3] [--bisect 3]
//                      [--sweep 0|1]
#include <sys/sysinfo.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <map>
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

struct Options {
  int domain = 0;
  std::string sleighd = Bin("sleighd");  // --sleighd: another build, for before/after runs
  // --security PROJ: DDS Security on, with the identities PROJ/identities/srv (server role) for
  // sleighd and PROJ/identities/bench (admin) for this process (security/sleigh-security.sh).
  std::string security;
  int start = 50;
  int max = 6400;
  double window = 10.0;  // [s]
  double warmup = 3.0;   // [s]
  int bisect = 3;
  bool sweep = true;  // ddsperf throughput by sample size (the batched-topic question)
};

// The serialized size of one State of the viscous sleigh with a short id: CDR header 4, id
// (4 + "v123" + NUL, padded) 12, seq 8, t x y theta 32, shape length 4 (+4 pad), velocity 4 + 16,
// tau lambda energy 24, mode and status 8: 116 bytes, rounded to ddsperf's granularity.
constexpr int kStateBytes = 120;

json RunFleet(int n, const Options& o) {
  json fleet = json::array();
  for (int i = 0; i < n; ++i)
    fleet.push_back(
        {{"id", "v" + std::to_string(i)}, {"model", "viscous"}, {"goal", "periodic:A=2,Omega=1"}});
  TempFile config(
      json{{"name", "bench"}, {"rate_hz", 100}, {"capacity", n}, {"fleet", fleet}}.dump());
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
  auto states = client.SubscribeState("", 4);
  auto clocks = client.SubscribeClock();
  std::optional<sleigh::client::Clock> clock;
  auto drain_clock = [&] {
    while (auto c = clocks->Next(0ms)) clock = c;
  };
  const auto warm_end = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                           std::chrono::duration<double>(o.warmup));
  while (Clock::now() < warm_end) {
    states->Next(5ms);
    drain_clock();
  }
  if (!clock) throw std::runtime_error("no clock from sleighd");
  const sleigh::client::Clock c0 = *clock;
  const double load0 = sleigh::bench::LoadAverage1();
  std::vector<uint32_t> per_tick(static_cast<size_t>(o.window * 100 * 1.5) + 1000, 0);
  uint64_t outside = 0;
  auto count = [&](const sleigh::client::State& s) {
    if (s.seq > c0.tick && s.seq - c0.tick < per_tick.size())
      ++per_tick[s.seq - c0.tick];
    else
      ++outside;
  };
  const auto window_end = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                             std::chrono::duration<double>(o.window));
  while (Clock::now() < window_end) {
    if (auto s = states->Next(5ms)) count(*s);
    drain_clock();
  }
  const sleigh::client::Clock c1 = *clock;
  const auto tail_end = Clock::now() + 300ms;  // states of the last ticks still in flight
  while (Clock::now() < tail_end)
    if (auto s = states->Next(5ms)) count(*s);
  const auto info = client.Server(2s);

  const uint64_t executed = c1.tick - c0.tick;
  const uint64_t missed = c1.missed_ticks - c0.missed_ticks;
  uint64_t received = 0;
  for (uint64_t k = 1; k <= executed && k < per_tick.size(); ++k) received += per_tick[k];
  const double wall = c1.wall_time - c0.wall_time;
  json r;
  r["instances"] = n;
  r["window_s"] = wall;
  r["ticks"] = executed;
  r["missed_ticks"] = missed;
  r["missed_fraction"] = executed + missed > 0
                             ? static_cast<double>(missed) / static_cast<double>(executed + missed)
                             : 1.0;
  r["received_fraction"] =
      executed > 0 ? static_cast<double>(received) / (static_cast<double>(n) * executed) : 0.0;
  r["states_per_s"] = wall > 0 ? static_cast<double>(received) / wall : 0.0;
  if (info) {
    r["lateness_p50_ms"] = info->lateness_p50 * 1e3;
    r["lateness_p99_ms"] = info->lateness_p99 * 1e3;
    r["server_load"] = info->load;  // busy fraction of the simulation thread
  }
  r["loadavg_1min_before"] = load0;
  r["loadavg_1min_after"] = sleigh::bench::LoadAverage1();
  r["ok"] = r["missed_fraction"].get<double>() < 0.01;
  std::fprintf(stderr, "fleet N=%d: missed %.3f %%, received %.3f %%, p99 %.2f ms, load %.2f\n", n,
               100.0 * r["missed_fraction"].get<double>(),
               100.0 * r["received_fraction"].get<double>(), r.value("lateness_p99_ms", 0.0),
               r.value("server_load", 0.0));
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
    else if (a == "--start")
      o.start = std::stoi(v);
    else if (a == "--max")
      o.max = std::stoi(v);
    else if (a == "--window")
      o.window = std::stod(v);
    else if (a == "--warmup")
      o.warmup = std::stod(v);
    else if (a == "--bisect")
      o.bisect = std::stoi(v);
    else if (a == "--sweep")
      o.sweep = v != "0";
    else {
      std::fprintf(stderr, "unknown option %s\n", a.c_str());
      return 2;
    }
  }
  try {
    const json load_start = sleigh::bench::LoadAverage();
    json runs = json::array();
    int good = 0, bad = 0;
    for (int n = o.start; n <= o.max; n *= 2) {
      runs.push_back(RunFleet(n, o));
      if (runs.back()["ok"])
        good = n;
      else {
        bad = n;
        break;
      }
    }
    for (int k = 0; k < o.bisect && bad > 0 && bad - good > 10; ++k) {
      const int mid = (good + bad) / 2 / 10 * 10;
      if (mid <= good) break;
      runs.push_back(RunFleet(mid, o));
      if (runs.back()["ok"])
        good = mid;
      else
        bad = mid;
    }
    json best;
    for (const auto& r : runs)
      if (r["instances"] == good) best = r;
    json out;
    out["benchmark"] = "fleet";
    out["rate_hz"] = 100;
    out["model"] = "viscous, periodic:A=2,Omega=1";
    out["cpus"] = get_nprocs();
    out["sleighd"] = o.sleighd;
    out["security"] = !o.security.empty();
    out["window_s"] = o.window;
    out["warmup_s"] = o.warmup;
    out["loadavg_start"] = load_start;
    out["largest_instances_under_1pct_missed"] = good;
    out["first_failing_instances"] = bad;
    out["runs"] = runs;
    if (good > 0) {
      const double fleet_rate = best["states_per_s"];
      // The same traffic pattern through ddsperf: bursts of `good` samples at 100 Hz.
      json same = sleigh::bench::DdsPerfThroughput(
          o.domain, {"-u", "-n", std::to_string(good)},
          {"pub", "100Hz", "burst", std::to_string(good), "size", std::to_string(kStateBytes)},
          8.0);
      // The ceiling: reliable (no loss, flow-controlled), as fast as possible, same size.
      json ceiling = sleigh::bench::DdsPerfThroughput(
          o.domain, {}, {"pub", "size", std::to_string(kStateBytes)}, 8.0);
      out["ddsperf_same_pattern"] = same;
      out["ddsperf_as_fast_as_possible"] = ceiling;
      if (same["samples_per_s"].is_number())
        out["ratio_fleet_to_ddsperf_same_pattern"] =
            fleet_rate / same["samples_per_s"].get<double>();
      if (ceiling["samples_per_s"].is_number())
        out["ratio_fleet_to_ddsperf_ceiling"] = fleet_rate / ceiling["samples_per_s"].get<double>();
    }
    if (o.sweep) {
      // Could a batched fleet-state topic (many states per sample) carry 10 000 instances at
      // 100 Hz (1e6 states/s)? ddsperf as fast as possible, reliable, with samples of one
      // 64-byte state and of batches of 10, 100 and 1000 of them; states/s = bytes/s / 64.
      json sweep = json::array();
      for (int states_per_sample : {1, 10, 100, 1000}) {
        const int bytes = 64 * states_per_sample;
        json r = sleigh::bench::DdsPerfThroughput(o.domain, {},
                                                  {"pub", "size", std::to_string(bytes)}, 8.0);
        r["states_per_sample"] = states_per_sample;
        if (r["samples_per_s"].is_number())
          r["states_per_s"] = r["samples_per_s"].get<double>() * states_per_sample;
        std::fprintf(stderr, "ddsperf %d B: %.0f samples/s = %.0f states/s\n", bytes,
                     r["samples_per_s"].is_number() ? r["samples_per_s"].get<double>() : 0.0,
                     r.value("states_per_s", 0.0));
        sweep.push_back(r);
      }
      out["ddsperf_by_size"] = sweep;
    }
    out["loadavg_end"] = sleigh::bench::LoadAverage();
    std::printf("%s\n", out.dump(2).c_str());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "sleigh-fleet-bench: %s\n", e.what());
    return 1;
  }
}
