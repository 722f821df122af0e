// Memory benchmark (JSON on stdout; run by tests/bench/run_memory.sh, not by ctest).
//
// 1. Resident set per instance: sleighd starts with an empty fleet (100 Hz, real time); this
//    process subscribes to every state, reads VmRSS of sleighd from /proc/<pid>/status, spawns
//    N viscous instances (the fleet benchmark's open-loop input) by request, lets every instance
//    publish for a few seconds (so DDS has its per-instance state), reads VmRSS again:
//    (after - before) / N.
// 2. Growth: the same server keeps stepping and publishing the N instances for --duration
//    seconds while this process receives every state; VmRSS is sampled every --sample seconds.
//    Reported: the samples, their least-squares slope [kB/min] over the whole run and over its
//    second half, and last - first. Flat means the slope times the run is small against one
//    instance's share (nothing grows per tick).
//
//   sleigh-memory-bench --domain D [--sleighd PATH] [--instances 900] [--duration 60] [--sample 5]
//   [--settle 5]
#include <sys/sysinfo.h>

#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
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
  int instances = 900;
  double duration = 60.0;  // [s] of the growth run
  double sample = 5.0;     // [s] between RSS samples
  double settle = 5.0;     // [s] after the spawns, before the "after" reading
};

Clock::duration Seconds(double s) {
  return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
}

// Each mapping of a process by "start name" (an arena that grows keeps its start, its end moves):
// its size and resident kB, from /proc/<pid>/smaps.
struct Mapping {
  long size_kb = 0;
  long rss_kb = 0;
};
using Mappings = std::map<std::string, Mapping>;

Mappings ReadMappings(pid_t pid) {
  Mappings m;
  std::ifstream in("/proc/" + std::to_string(pid) + "/smaps");
  std::string line, current;
  while (std::getline(in, line)) {
    std::istringstream words(line);
    std::string first;
    words >> first;
    if (first == "Rss:") {
      words >> m[current].rss_kb;
    } else if (first.find('-') != std::string::npos && first.back() != ':') {
      std::string perms, offset, dev, inode, name;
      words >> perms >> offset >> dev >> inode >> name;
      const size_t dash = first.find('-');
      const unsigned long long lo = std::stoull(first.substr(0, dash), nullptr, 16);
      const unsigned long long hi = std::stoull(first.substr(dash + 1), nullptr, 16);
      current = first.substr(0, dash) + " " + (name.empty() ? "[anon]" : name);
      m[current].size_kb = static_cast<long>((hi - lo) / 1024);
    }
  }
  return m;
}

// Where the resident set went over the run: every mapping whose Rss changed, with its size, so
// that a slope can be told apart into the allocator's arenas ([heap], the [anon] ones of a thread)
// and buffers of fixed size filling up (Cyclone's receive buffer is one [anon] mapping of
// Internal/ReceiveBufferSize, 1 MiB + 4 kB by default).
json Growth(const Mappings& before, const Mappings& after) {
  json g = json::array();
  for (const auto& [key, now] : after) {
    const auto it = before.find(key);
    const long was = it == before.end() ? 0 : it->second.rss_kb;
    if (now.rss_kb != was)
      g.push_back({{"mapping", key},
                   {"size_kb", now.size_kb},
                   {"rss_kb", now.rss_kb},
                   {"growth_kb", now.rss_kb - was}});
  }
  for (const auto& [key, was] : before)
    if (!after.count(key) && was.rss_kb != 0)
      g.push_back({{"mapping", key}, {"size_kb", 0}, {"rss_kb", 0}, {"growth_kb", -was.rss_kb}});
  return g;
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
    else if (a == "--instances")
      o.instances = std::stoi(v);
    else if (a == "--duration")
      o.duration = std::stod(v);
    else if (a == "--sample")
      o.sample = std::stod(v);
    else if (a == "--settle")
      o.settle = std::stod(v);
    else {
      std::fprintf(stderr, "unknown option %s\n", a.c_str());
      return 2;
    }
  }
  try {
    json out;
    out["benchmark"] = "memory";
    out["cpus"] = get_nprocs();
    out["sleighd"] = o.sleighd;
    out["instances"] = o.instances;
    out["loadavg_before"] = sleigh::bench::LoadAverage();
    TempFile config(json{
        {"name", "memory"}, {"rate_hz", 100}, {"capacity", o.instances}, {"fleet", json::array()}}
                        .dump());
    Process server({o.sleighd, "--config", config.path(), "--domain", std::to_string(o.domain),
                    "--log-level", "warn"});
    sleigh::client::ClientOptions co;
    co.domain = o.domain;
    co.timeout = 30s;
    sleigh::client::Client client(co);
    client.List();
    auto states = client.SubscribeState("", 4);
    uint64_t received = 0;
    // Receives states until `until`; the subscriber keeps up all the time, as in the fleet bench.
    auto drain_until = [&](Clock::time_point until) {
      while (Clock::now() < until)
        if (states->Next(5ms)) ++received;
    };
    drain_until(Clock::now() + 2s);  // the empty server's DDS is up and matched
    const long before_kb = sleigh::bench::StatusKb(server.pid());

    const auto spawn_start = Clock::now();
    sleigh::client::SpawnOptions spawn;
    spawn.model = "viscous";
    sleigh::control::PeriodicGoal periodic;
    periodic.torque.A = 2.0;  // [N m], as the fleet benchmark's periodic:A=2,Omega=1
    periodic.torque.Omega = 1.0;
    spawn.goal = periodic;
    for (int i = 0; i < o.instances; ++i) {
      spawn.id = "m" + std::to_string(i);
      client.Spawn(spawn);
      while (states->Next(0ms)) ++received;
    }
    const double spawn_s = std::chrono::duration<double>(Clock::now() - spawn_start).count();
    drain_until(Clock::now() + Seconds(o.settle));
    const long after_kb = sleigh::bench::StatusKb(server.pid());
    out["rss_before_kb"] = before_kb;
    out["rss_after_kb"] = after_kb;
    out["spawn_s"] = spawn_s;
    out["rss_per_instance_kb"] = static_cast<double>(after_kb - before_kb) / o.instances;

    // Growth at this fleet size: samples [s since the first, kB].
    json samples = json::array();
    std::vector<double> ts, kbs;
    const auto run_start = Clock::now();
    const uint64_t received0 = received;
    const Mappings mappings_at_start = ReadMappings(server.pid());
    for (int k = 0;; ++k) {
      const auto at = run_start + Seconds(k * o.sample);
      if (at > run_start + Seconds(o.duration)) break;
      drain_until(at);
      const double t = std::chrono::duration<double>(Clock::now() - run_start).count();
      const long kb = sleigh::bench::StatusKb(server.pid());
      samples.push_back({{"t_s", t}, {"rss_kb", kb}});
      ts.push_back(t);
      kbs.push_back(static_cast<double>(kb));
    }
    const double run_s = std::chrono::duration<double>(Clock::now() - run_start).count();
    const auto info = client.Server(2s);
    out["duration_s"] = run_s;
    out["rss_samples"] = samples;
    out["rss_slope_kb_per_min"] = 60.0 * sleigh::bench::Slope(ts, kbs);
    out["rss_growth_kb"] = kbs.empty() ? 0.0 : kbs.back() - kbs.front();
    // The first minutes grow in steps (allocator and DDS pools warming up under the load);
    // the second half's slope is the one a long run extrapolates.
    const size_t half = ts.size() / 2;
    out["rss_slope_second_half_kb_per_min"] =
        60.0 * sleigh::bench::Slope(std::vector<double>(ts.begin() + half, ts.end()),
                                    std::vector<double>(kbs.begin() + half, kbs.end()));
    out["rss_hwm_kb"] = sleigh::bench::StatusKb(server.pid(), "VmHWM");
    out["mappings_that_grew"] = Growth(mappings_at_start, ReadMappings(server.pid()));
    out["states_received_per_s"] =
        run_s > 0 ? static_cast<double>(received - received0) / run_s : 0.0;
    if (info) {
      out["server_ticks"] = info->ticks;
      out["server_missed_ticks"] = info->missed_ticks;
      out["server_lateness_p99_ms"] = info->lateness_p99 * 1e3;
    }
    out["loadavg_after"] = sleigh::bench::LoadAverage();
    std::fprintf(
        stderr, "memory N=%d: %.1f kB/instance, slope %.1f kB/min over %.0f s (growth %.0f kB)\n",
        o.instances, out["rss_per_instance_kb"].get<double>(),
        out["rss_slope_kb_per_min"].get<double>(), run_s, out["rss_growth_kb"].get<double>());
    std::printf("%s\n", out.dump(2).c_str());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "sleigh-memory-bench: %s\n", e.what());
    return 1;
  }
}
