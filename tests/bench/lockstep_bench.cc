// Lockstep benchmark (JSON on stdout; run by tests/bench/run_lockstep.sh, not by ctest).
//
// Steps per second of a synchronous world driven by N external controller processes
// (sleigh-speed-controller --lockstep, one per viscous instance), for each N given. One tick
// needs every controller's answer to the last state, so its floor is one DDS round trip
// (state out, torque back) plus the integration of the N instances: ddsperf ping/pong on the
// same domain, in the same run (1000 pings/s), gives the round trip alone, and
// `round_trips_per_step` = steps/s^-1 / ddsperf's median round trip says how many bare round trips
// one tick costs. Ticks are counted on the server's Clock (tick and wall_time of one steady clock).
//
//   sleigh-lockstep-bench --domain D [--controllers 1,10] [--seconds 10] [--warmup 1]
#include <signal.h>

#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdio>
#include <memory>
#include <optional>
#include <sstream>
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

struct Options {
  int domain = 0;
  std::vector<int> controllers{1, 10};
  double seconds = 10.0;  // [s] measured window per N
  double warmup = 1.0;    // [s]
};

Options Parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (i + 1 >= argc) throw std::invalid_argument(a + " needs a value");
    const std::string v = argv[++i];
    if (a == "--domain")
      o.domain = std::stoi(v);
    else if (a == "--seconds")
      o.seconds = std::stod(v);
    else if (a == "--warmup")
      o.warmup = std::stod(v);
    else if (a == "--controllers") {
      o.controllers.clear();
      std::stringstream ss(v);
      for (std::string n; std::getline(ss, n, ',');) o.controllers.push_back(std::stoi(n));
    } else {
      throw std::invalid_argument("unknown option " + a);
    }
  }
  return o;
}

// The newest Clock sample within `wait` (drains older ones).
std::optional<sleigh::client::Clock> Newest(sleigh::client::ClockStream& clock,
                                            std::chrono::milliseconds wait) {
  std::optional<sleigh::client::Clock> last;
  const auto end = std::chrono::steady_clock::now() + wait;
  while (std::chrono::steady_clock::now() < end) {
    auto c = clock.Next(5ms);
    if (c)
      last = c;
    else if (last)
      break;
  }
  return last;
}

json Measure(const Options& o, int n) {
  namespace client = sleigh::client;
  json fleet = json::array();
  for (int i = 0; i < n; ++i)
    fleet.push_back({{"id", "v" + std::to_string(i)}, {"model", "viscous"}});
  const json config = {{"name", "bench"},
                       {"time_mode", "synchronous"},
                       {"paused", true},
                       {"lockstep_timeout", 10},
                       {"fleet", fleet}};
  TempFile file(config.dump());
  Process server({Bin("sleighd"), "--config", file.path(), "--domain", std::to_string(o.domain),
                  "--log-level", "warn"});
  client::ClientOptions options;
  options.domain = o.domain;
  options.timeout = 10s;
  client::Client c(options);
  c.List();
  std::vector<std::unique_ptr<Process>> controllers;
  for (int i = 0; i < n; ++i)
    controllers.push_back(std::make_unique<Process>(std::vector<std::string>{
        Bin("sleigh-speed-controller"), "--domain", std::to_string(o.domain), "--id",
        "v" + std::to_string(i), "--lockstep", "--lease", "3", "--report", "0"}));
  // Every controller registered (ServerInfo comes once a second).
  const auto give_up = std::chrono::steady_clock::now() + 30s;
  for (;;) {
    const auto info = c.Server(2s);
    if (info && static_cast<int>(info->controllers) == n) break;
    if (std::chrono::steady_clock::now() > give_up)
      throw std::runtime_error("controllers did not all register");
    std::this_thread::sleep_for(200ms);
  }
  auto clock = c.SubscribeClock();
  c.Resume();
  std::this_thread::sleep_for(std::chrono::duration<double>(o.warmup));
  const auto first = Newest(*clock, 1s);
  std::this_thread::sleep_for(std::chrono::duration<double>(o.seconds));
  const auto last = Newest(*clock, 1s);
  if (!first || !last || last->wall_time <= first->wall_time)
    throw std::runtime_error("no clock samples");
  const double steps_per_s =
      static_cast<double>(last->tick - first->tick) / (last->wall_time - first->wall_time);
  for (auto& p : controllers) p->Signal(SIGTERM);
  controllers.clear();
  return {{"controllers", n},
          {"ticks", last->tick - first->tick},
          {"wall_s", last->wall_time - first->wall_time},
          {"steps_per_s", steps_per_s}};
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const Options o = Parse(argc, argv);
    json out;
    out["benchmark"] = "lockstep";
    out["load_before"] = sleigh::bench::LoadAverage();
    const json ping = sleigh::bench::DdsPerfPing(o.domain, 5.0, 1000, 64);
    out["ddsperf_ping"] = ping;
    json runs = json::array();
    for (int n : o.controllers) {
      json r = Measure(o, n);
      if (ping.contains("rtt_p50_ms") && ping["rtt_p50_ms"].get<double>() > 0.0)
        r["round_trips_per_step"] =
            1000.0 / r["steps_per_s"].get<double>() / ping["rtt_p50_ms"].get<double>();
      runs.push_back(r);
      std::fprintf(stderr, "%d controllers: %.0f steps/s\n", n, r["steps_per_s"].get<double>());
    }
    out["runs"] = runs;
    out["load_after"] = sleigh::bench::LoadAverage();
    std::printf("%s\n", out.dump(2).c_str());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "sleigh-lockstep-bench: error: %s\n", e.what());
    return 1;
  }
}
