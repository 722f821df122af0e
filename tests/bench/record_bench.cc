// Recorder benchmark (JSON on stdout; run by tests/bench/run_record.sh, not by ctest).
//
// For N viscous instances (open-loop periodic input) stepped at 100 Hz by a real sleighd process,
// a real sleigh-record process records the state and clock topics while this process subscribes
// to the states too (the fleet's rate as a client sees it, in the same run). Over a window of W
// seconds after a warm-up, with the recorded ticks k0 < k < k1 (the first and last recorded
// state seq, both excluded: the recorder starts and stops inside them):
//   recorded_fraction  states in the file with seq in (k0, k1) / (N (k1 - k0 - 1))
//   client_fraction    states this process received with seq in (k0, k1) / the same
//   recorded_states_per_s   recorded states / (their log-time span)
//   fleet_states_per_s      N x executed ticks / wall time (from sleigh/clock: what the server
//                           published, missed ticks excluded)
//   recorder_cpu            the recorder's user + system CPU seconds / wall seconds
// A run is lossless when recorded_fraction is exactly 1. N doubles from --start to --max for
// each compression until a run loses a state; the answer per compression is the lossless run
// with the highest recorded rate, beside the fleet's rate in that run. Missed ticks are the
// server's (they lower the fleet's rate and the recorder's alike) and do not end the sweep: on a
// loaded machine the server misses ticks long before the recorder loses a state.
//
//   sleigh-record-bench --domain D [--start 100] [--max 1600] [--window 10] [--warmup 3]
//                       [--compression none,zstd]
#include <sys/sysinfo.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "dds_bench.h"
#include "process.h"
#include "sleigh/client/client.h"
#include "sleigh/record/mcap_reader.h"
#include "sleigh/record/recording.h"

namespace {

using namespace std::chrono_literals;
using nlohmann::json;
using sleigh::testing::Bin;
using sleigh::testing::Process;
using sleigh::testing::TempFile;
using Clock = std::chrono::steady_clock;

struct Options {
  int domain = 0;
  int start = 100;
  int max = 1600;
  double window = 10.0;  // [s]
  double warmup = 3.0;   // [s]
  std::vector<std::string> compressions{"none", "zstd"};
};

// utime + stime of /proc/<pid>/stat [s]; -1 when unreadable.
double CpuSeconds(pid_t pid) {
  std::ifstream f("/proc/" + std::to_string(pid) + "/stat");
  std::string text((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  const size_t paren = text.rfind(')');
  if (paren == std::string::npos) return -1.0;
  std::istringstream rest(text.substr(paren + 2));  // fields from 3 (state) on
  std::string field;
  double utime = 0, stime = 0;
  for (int i = 3; i <= 15 && rest >> field; ++i) {
    if (i == 14) utime = std::stod(field);
    if (i == 15) stime = std::stod(field);
  }
  return (utime + stime) / static_cast<double>(sysconf(_SC_CLK_TCK));
}

Clock::duration Seconds(double s) {
  return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
}

json RunRecording(int n, const std::string& compression, const Options& o) {
  json fleet = json::array();
  for (int i = 0; i < n; ++i)
    fleet.push_back(
        {{"id", "v" + std::to_string(i)}, {"model", "viscous"}, {"goal", "periodic:A=2,Omega=1"}});
  TempFile config(
      json{{"name", "bench"}, {"rate_hz", 100}, {"capacity", n}, {"fleet", fleet}}.dump());
  Process server({Bin("sleighd"), "--config", config.path(), "--domain", std::to_string(o.domain),
                  "--log-level", "warn"});

  sleigh::client::ClientOptions co;
  co.domain = o.domain;
  co.timeout = 30s;
  sleigh::client::Client client(co);
  client.List();
  auto states = client.SubscribeState("", 4);
  auto clocks = client.SubscribeClock();
  std::optional<sleigh::client::Clock> clock;
  std::map<uint64_t, uint32_t> client_per_tick;
  auto pump = [&](Clock::time_point until) {
    while (Clock::now() < until) {
      if (auto s = states->Next(5ms)) ++client_per_tick[s->seq];
      while (auto c = clocks->Next(0ms)) clock = c;
    }
  };
  pump(Clock::now() + Seconds(o.warmup));  // the fleet up, the client matched
  if (!clock) throw std::runtime_error("no clock from sleighd");

  const std::string path = "/tmp/sleigh-record-bench-" + std::to_string(getpid()) + ".mcap";
  Process recorder({Bin("sleigh-record"), "--domain", std::to_string(o.domain), "--topics",
                    "state,clock", "--compression", compression, "--progress", "0", "--force",
                    path});
  pump(Clock::now() + 2s);  // the recorder matched the server's writers
  const sleigh::client::Clock c0 = *clock;
  const double cpu0 = CpuSeconds(recorder.pid());
  const auto t0 = Clock::now();
  const double load0 = sleigh::bench::LoadAverage1();
  pump(t0 + Seconds(o.window));
  const sleigh::client::Clock c1 = *clock;
  const double cpu1 = CpuSeconds(recorder.pid());
  const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
  recorder.Signal(SIGINT);
  const int status = recorder.Wait(30s);
  pump(Clock::now() + 300ms);  // the client's last states in flight
  if (status != 0)
    throw std::runtime_error("sleigh-record exited " + std::to_string(status) + ": " +
                             recorder.err());

  std::map<uint64_t, uint32_t> recorded_per_tick;
  uint64_t first_log = 0, last_log = 0, recorded = 0;
  {
    sleigh::record::McapReader reader(path);
    const sleigh::record::McapChannel* channel = nullptr;
    while (auto m = reader.Next()) {
      if (channel == nullptr) channel = reader.ChannelOf(sleigh::protocol::State::kTopic);
      if (channel == nullptr || m->channel_id != channel->id) continue;
      const auto s = sleigh::record::Decode<sleigh::protocol::State>(m->data, m->size);
      ++recorded_per_tick[s.seq];
      if (recorded++ == 0) first_log = m->log_time;
      last_log = m->log_time;
    }
  }
  const long file_bytes =
      static_cast<long>(std::ifstream(path, std::ios::binary | std::ios::ate).tellg());
  std::remove(path.c_str());
  if (recorded_per_tick.size() < 3)
    throw std::runtime_error("the recording holds fewer than 3 ticks");

  const uint64_t k0 = recorded_per_tick.begin()->first, k1 = recorded_per_tick.rbegin()->first;
  uint64_t inside = 0, client_inside = 0;
  for (const auto& [k, count] : recorded_per_tick)
    if (k > k0 && k < k1) inside += count;
  for (const auto& [k, count] : client_per_tick)
    if (k > k0 && k < k1) client_inside += count;
  const double expected = static_cast<double>(n) * static_cast<double>(k1 - k0 - 1);
  const uint64_t executed = c1.tick - c0.tick, missed = c1.missed_ticks - c0.missed_ticks;
  const double fleet_wall = c1.wall_time - c0.wall_time;
  json r;
  r["instances"] = n;
  r["compression"] = compression;
  r["recorded_ticks"] = k1 - k0 - 1;
  r["recorded_fraction"] = static_cast<double>(inside) / expected;
  r["client_fraction"] = static_cast<double>(client_inside) / expected;
  r["lost_states"] = expected - static_cast<double>(inside);
  r["recorded_states_per_s"] =
      last_log > first_log
          ? static_cast<double>(recorded) / (static_cast<double>(last_log - first_log) * 1e-9)
          : 0.0;
  r["fleet_states_per_s"] =
      fleet_wall > 0 ? static_cast<double>(n) * static_cast<double>(executed) / fleet_wall : 0.0;
  r["missed_fraction"] = executed + missed > 0
                             ? static_cast<double>(missed) / static_cast<double>(executed + missed)
                             : 1.0;
  r["recorder_cpu"] = cpu0 >= 0 && cpu1 >= 0 ? (cpu1 - cpu0) / wall : -1.0;
  r["file_bytes"] = file_bytes;
  r["bytes_per_state"] =
      recorded > 0 ? static_cast<double>(file_bytes) / static_cast<double>(recorded) : 0.0;
  r["recorder_last_line"] = [&] {
    const std::string e = recorder.err();
    const size_t at = e.rfind("sleigh-record: wrote");
    return at == std::string::npos ? std::string() : e.substr(at, e.find('\n', at) - at);
  }();
  r["loadavg_1min_before"] = load0;
  r["loadavg_1min_after"] = sleigh::bench::LoadAverage1();
  r["lossless"] = inside == static_cast<uint64_t>(expected);
  std::fprintf(stderr,
               "record N=%d %s: recorded %.4f %% (client %.4f %%) of %llu ticks, %.0f states/s "
               "(fleet %.0f/s), "
               "recorder cpu %.2f, missed %.2f %%\n",
               n, compression.c_str(), 100.0 * r["recorded_fraction"].get<double>(),
               100.0 * r["client_fraction"].get<double>(),
               static_cast<unsigned long long>(k1 - k0 - 1),
               r["recorded_states_per_s"].get<double>(), r["fleet_states_per_s"].get<double>(),
               r["recorder_cpu"].get<double>(), 100.0 * r["missed_fraction"].get<double>());
  return r;
}

std::vector<std::string> Split(const std::string& s) {
  std::vector<std::string> out(1);
  for (char c : s) {
    if (c == ',')
      out.emplace_back();
    else
      out.back() += c;
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i], v = argv[i + 1];
    if (a == "--domain")
      o.domain = std::stoi(v);
    else if (a == "--start")
      o.start = std::stoi(v);
    else if (a == "--max")
      o.max = std::stoi(v);
    else if (a == "--window")
      o.window = std::stod(v);
    else if (a == "--warmup")
      o.warmup = std::stod(v);
    else if (a == "--compression")
      o.compressions = Split(v);
    else {
      std::fprintf(stderr, "unknown option %s\n", a.c_str());
      return 2;
    }
  }
  try {
    json out;
    out["benchmark"] = "record";
    out["rate_hz"] = 100;
    out["model"] = "viscous, periodic:A=2,Omega=1";
    out["topics"] = "state,clock";
    out["cpus"] = get_nprocs();
    out["window_s"] = o.window;
    out["loadavg_start"] = sleigh::bench::LoadAverage();
    json runs = json::array(), best = json::object();
    for (const std::string& c : o.compressions) {
      json good;  // the lossless run with the highest recorded rate (not always the largest N:
                  // a server that misses ticks publishes fewer states)
      for (int n = o.start; n <= o.max; n *= 2) {
        runs.push_back(RunRecording(n, c, o));
        if (!runs.back()["lossless"]) break;
        if (good.is_null() || runs.back()["recorded_states_per_s"] > good["recorded_states_per_s"])
          good = runs.back();
      }
      best[c] = good.is_null() ? json()
                               : json{{"instances", good["instances"]},
                                      {"recorded_states_per_s", good["recorded_states_per_s"]},
                                      {"fleet_states_per_s", good["fleet_states_per_s"]},
                                      {"recorder_cpu", good["recorder_cpu"]},
                                      {"bytes_per_state", good["bytes_per_state"]}};
    }
    out["fastest_lossless"] = best;
    out["runs"] = runs;
    out["loadavg_end"] = sleigh::bench::LoadAverage();
    std::printf("%s\n", out.dump(2).c_str());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "sleigh-record-bench: %s\n", e.what());
    return 1;
  }
}
