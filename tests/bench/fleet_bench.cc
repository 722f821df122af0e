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
//   sleigh-fleet-bench --domain D [--start 50] [--max 6400] [--window 10] [--warmup 3] [--bisect 3]
#include <sys/sysinfo.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <map>
#include <regex>
#include <string>
#include <thread>
#include <vector>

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
  int start = 50;
  int max = 6400;
  double window = 10.0;  // [s]
  double warmup = 3.0;   // [s]
  int bisect = 3;
};

// The serialized size of one State of the viscous sleigh with a short id: CDR header 4, id
// (4 + "v123" + NUL, padded) 12, seq 8, t x y theta 32, shape length 4 (+4 pad), velocity 4 + 16,
// tau lambda energy 24, mode and status 8: 116 bytes, rounded to ddsperf's granularity.
constexpr int kStateBytes = 120;

double LoadAverage() {
  double load[3] = {0, 0, 0};
  std::ifstream in("/proc/loadavg");
  in >> load[0] >> load[1] >> load[2];
  return load[0];
}

json RunFleet(int n, const Options& o) {
  json fleet = json::array();
  for (int i = 0; i < n; ++i)
    fleet.push_back({{"id", "v" + std::to_string(i)}, {"model", "viscous"}, {"goal", "periodic:A=2,Omega=1"}});
  TempFile config(json{{"name", "bench"}, {"rate_hz", 100}, {"capacity", n}, {"fleet", fleet}}.dump());
  Process server({Bin("sleighd"), "--config", config.path(), "--domain", std::to_string(o.domain), "--log-level", "warn"});

  sleigh::client::ClientOptions co;
  co.domain = o.domain;
  co.timeout = 30s;
  sleigh::client::Client client(co);
  client.List();
  auto states = client.SubscribeState("", 4);
  auto clocks = client.SubscribeClock();
  std::optional<sleigh::client::Clock> clock;
  auto drain_clock = [&] {
    while (auto c = clocks->Next(0ms)) clock = c;
  };
  const auto warm_end = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(o.warmup));
  while (Clock::now() < warm_end) {
    states->Next(5ms);
    drain_clock();
  }
  if (!clock) throw std::runtime_error("no clock from sleighd");
  const sleigh::client::Clock c0 = *clock;
  const double load0 = LoadAverage();
  std::vector<uint32_t> per_tick(static_cast<size_t>(o.window * 100 * 1.5) + 1000, 0);
  uint64_t outside = 0;
  auto count = [&](const sleigh::client::State& s) {
    if (s.seq > c0.tick && s.seq - c0.tick < per_tick.size()) ++per_tick[s.seq - c0.tick];
    else ++outside;
  };
  const auto window_end = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(o.window));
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
  r["missed_fraction"] = executed + missed > 0 ? static_cast<double>(missed) / static_cast<double>(executed + missed) : 1.0;
  r["received_fraction"] = executed > 0 ? static_cast<double>(received) / (static_cast<double>(n) * executed) : 0.0;
  r["states_per_s"] = wall > 0 ? static_cast<double>(received) / wall : 0.0;
  if (info) {
    r["lateness_p50_ms"] = info->lateness_p50 * 1e3;
    r["lateness_p99_ms"] = info->lateness_p99 * 1e3;
    r["server_load"] = info->load;  // busy fraction of the simulation thread
  }
  r["loadavg_1min_before"] = load0;
  r["ok"] = r["missed_fraction"].get<double>() < 0.01;
  std::fprintf(stderr, "fleet N=%d: missed %.3f %%, received %.3f %%, p99 %.2f ms, load %.2f\n", n,
               100.0 * r["missed_fraction"].get<double>(), 100.0 * r["received_fraction"].get<double>(),
               r.value("lateness_p99_ms", 0.0), r.value("server_load", 0.0));
  return r;
}

// Mean sub rate [samples/s] over the full seconds of a ddsperf sub run (first and last dropped).
// `common` goes to both sides (reliability, number of keys).
json DdsPerf(const std::vector<std::string>& common, const std::vector<std::string>& pub_args, const Options& o,
             double seconds) {
  std::vector<std::string> sub_argv{"/usr/bin/ddsperf", "-i", std::to_string(o.domain), "-D",
                                    std::to_string(static_cast<int>(seconds) + 2)};
  sub_argv.insert(sub_argv.end(), common.begin(), common.end());
  sub_argv.push_back("sub");
  Process sub(sub_argv);
  std::this_thread::sleep_for(500ms);
  std::vector<std::string> pub{"/usr/bin/ddsperf", "-i", std::to_string(o.domain), "-D",
                               std::to_string(static_cast<int>(seconds))};
  pub.insert(pub.end(), common.begin(), common.end());
  pub.insert(pub.end(), pub_args.begin(), pub_args.end());
  Process p(pub);
  p.Wait(std::chrono::seconds(static_cast<int>(seconds) + 10));
  sub.Wait(std::chrono::seconds(static_cast<int>(seconds) + 10));
  const std::regex line(R"(size (\d+) total \d+ lost (\d+) delta (\d+) lost (\d+) rate ([0-9.]+) kS/s)");
  std::vector<double> rates;
  uint64_t lost = 0, delivered = 0;
  const std::string text = sub.out();
  for (auto it = std::sregex_iterator(text.begin(), text.end(), line); it != std::sregex_iterator(); ++it) {
    rates.push_back(std::stod((*it)[5]) * 1e3);
    lost += std::stoull((*it)[4]);
    delivered += std::stoull((*it)[3]);
  }
  json r;
  r["options"] = common;
  r["pub"] = pub_args;
  if (rates.size() >= 3) {
    double sum = 0.0;
    for (size_t i = 1; i + 1 < rates.size(); ++i) sum += rates[i];
    r["samples_per_s"] = sum / static_cast<double>(rates.size() - 2);
  } else {
    r["samples_per_s"] = nullptr;
  }
  r["lost_fraction"] = delivered + lost > 0 ? static_cast<double>(lost) / static_cast<double>(delivered + lost) : 0.0;
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i], v = argv[i + 1];
    if (a == "--domain") o.domain = std::stoi(v);
    else if (a == "--start") o.start = std::stoi(v);
    else if (a == "--max") o.max = std::stoi(v);
    else if (a == "--window") o.window = std::stod(v);
    else if (a == "--warmup") o.warmup = std::stod(v);
    else if (a == "--bisect") o.bisect = std::stoi(v);
    else {
      std::fprintf(stderr, "unknown option %s\n", a.c_str());
      return 2;
    }
  }
  try {
    json runs = json::array();
    int good = 0, bad = 0;
    for (int n = o.start; n <= o.max; n *= 2) {
      runs.push_back(RunFleet(n, o));
      if (runs.back()["ok"]) good = n;
      else {
        bad = n;
        break;
      }
    }
    for (int k = 0; k < o.bisect && bad > 0 && bad - good > 10; ++k) {
      const int mid = (good + bad) / 2 / 10 * 10;
      if (mid <= good) break;
      runs.push_back(RunFleet(mid, o));
      if (runs.back()["ok"]) good = mid;
      else bad = mid;
    }
    json best;
    for (const auto& r : runs)
      if (r["instances"] == good) best = r;
    json out;
    out["benchmark"] = "fleet";
    out["rate_hz"] = 100;
    out["model"] = "viscous, periodic:A=2,Omega=1";
    out["cpus"] = get_nprocs();
    out["largest_instances_under_1pct_missed"] = good;
    out["first_failing_instances"] = bad;
    out["runs"] = runs;
    if (good > 0) {
      const double fleet_rate = best["states_per_s"];
      // The same traffic pattern through ddsperf: bursts of `good` samples at 100 Hz.
      json same = DdsPerf({"-u", "-n", std::to_string(good)},
                          {"pub", "100Hz", "burst", std::to_string(good), "size", std::to_string(kStateBytes)}, o, 8.0);
      // The ceiling: reliable (no loss, flow-controlled), as fast as possible, same size.
      json ceiling = DdsPerf({}, {"pub", "size", std::to_string(kStateBytes)}, o, 8.0);
      out["ddsperf_same_pattern"] = same;
      out["ddsperf_as_fast_as_possible"] = ceiling;
      if (same["samples_per_s"].is_number())
        out["ratio_fleet_to_ddsperf_same_pattern"] = fleet_rate / same["samples_per_s"].get<double>();
      if (ceiling["samples_per_s"].is_number())
        out["ratio_fleet_to_ddsperf_ceiling"] = fleet_rate / ceiling["samples_per_s"].get<double>();
    }
    std::printf("%s\n", out.dump(2).c_str());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "sleigh-fleet-bench: %s\n", e.what());
    return 1;
  }
}
