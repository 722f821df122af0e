#include "dds_bench.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <fstream>
#include <regex>
#include <sstream>
#include <thread>

#include "process.h"

namespace sleigh::bench {

using nlohmann::json;
using sleigh::testing::Process;

json LoadAverage() {
  double load[3] = {-1, -1, -1};
  std::ifstream in("/proc/loadavg");
  in >> load[0] >> load[1] >> load[2];
  return json{{"1min", load[0]}, {"5min", load[1]}, {"15min", load[2]}};
}

double LoadAverage1() { return LoadAverage()["1min"].get<double>(); }

long StatusKb(pid_t pid, const char* field) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  const std::string key = std::string(field) + ":";
  std::string line;
  while (std::getline(in, line)) {
    if (line.compare(0, key.size(), key) != 0) continue;
    std::istringstream rest(line.substr(key.size()));
    long kb = -1;
    rest >> kb;  // "VmRSS:	  12345 kB"
    return kb;
  }
  return -1;
}

double Percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const auto rank = static_cast<size_t>(std::ceil(p * static_cast<double>(v.size())));
  return v[std::min(v.size() - 1, rank > 0 ? rank - 1 : 0)];
}

double Slope(const std::vector<double>& x, const std::vector<double>& y) {
  const size_t n = std::min(x.size(), y.size());
  if (n < 2) return 0.0;
  double mx = 0, my = 0;
  for (size_t i = 0; i < n; ++i) mx += x[i], my += y[i];
  mx /= static_cast<double>(n);
  my /= static_cast<double>(n);
  double sxy = 0, sxx = 0;
  for (size_t i = 0; i < n; ++i) sxy += (x[i] - mx) * (y[i] - my), sxx += (x[i] - mx) * (x[i] - mx);
  return sxx > 0 ? sxy / sxx : 0.0;
}

namespace {

std::vector<std::string> DdsPerfArgv(int domain, double seconds,
                                     const std::vector<std::string>& rest) {
  std::vector<std::string> argv{"/usr/bin/ddsperf", "-i", std::to_string(domain), "-D",
                                std::to_string(static_cast<int>(std::ceil(seconds)))};
  argv.insert(argv.end(), rest.begin(), rest.end());
  return argv;
}

}  // namespace

json DdsPerfThroughput(int domain, const std::vector<std::string>& common,
                       const std::vector<std::string>& pub_args, double seconds) {
  std::vector<std::string> sub_args = common;
  sub_args.push_back("sub");
  // The sub outlives the pub by 2 s so that it prints the pub's last full second.
  Process sub(DdsPerfArgv(domain, seconds + 2, sub_args));
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  std::vector<std::string> pub_all = common;
  pub_all.insert(pub_all.end(), pub_args.begin(), pub_args.end());
  Process pub(DdsPerfArgv(domain, seconds, pub_all));
  const auto limit = std::chrono::seconds(static_cast<int>(seconds) + 10);
  pub.Wait(limit);
  sub.Wait(limit);
  // "[pid] 3.000  size 120 total 1503000 lost 0 delta 500000 lost 0 rate 500.00 kS/s 480.00 Mb/s
  // ..."
  const std::regex line(
      R"(size (\d+) total \d+ lost \d+ delta (\d+) lost (\d+) rate ([0-9.]+) kS/s)");
  std::vector<double> rates;
  uint64_t lost = 0, delivered = 0, size = 0;
  const std::string text = sub.out();
  for (auto it = std::sregex_iterator(text.begin(), text.end(), line); it != std::sregex_iterator();
       ++it) {
    size = std::stoull((*it)[1]);
    delivered += std::stoull((*it)[2]);
    lost += std::stoull((*it)[3]);
    rates.push_back(std::stod((*it)[4]) * 1e3);
  }
  json r;
  r["options"] = common;
  r["pub"] = pub_args;
  r["seconds_reported"] = rates.size();
  if (rates.size() >= 3) {
    double sum = 0.0;
    for (size_t i = 1; i + 1 < rates.size(); ++i) sum += rates[i];
    const double rate = sum / static_cast<double>(rates.size() - 2);
    r["samples_per_s"] = rate;
    r["bytes_per_s"] = rate * static_cast<double>(size);
  } else {
    r["samples_per_s"] = nullptr;
  }
  r["lost_fraction"] = delivered + lost > 0
                           ? static_cast<double>(lost) / static_cast<double>(delivered + lost)
                           : 0.0;
  return r;
}

json DdsPerfPing(int domain, double seconds, int rate_hz, int size) {
  Process pong(DdsPerfArgv(domain, seconds + 3, {"pong"}));
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  Process ping(DdsPerfArgv(domain, seconds,
                           {"ping", std::to_string(rate_hz) + "Hz", "size", std::to_string(size)}));
  ping.Wait(std::chrono::seconds(static_cast<int>(seconds) + 10));
  pong.Signal(SIGTERM);
  // "[pid] 2.000  host:pid size 12 mean 142.8us min 58.4us 50% 150.1us 90% 184.5us 99% 221.0us max
  // 221.0us cnt 100"
  const std::regex line(
      R"(size \d+ mean [0-9.]+us min [0-9.]+us 50% ([0-9.]+)us 90% [0-9.]+us 99% ([0-9.]+)us max ([0-9.]+)us cnt (\d+))");
  std::vector<double> p50, p99;
  double max_ms = 0.0;
  uint64_t count = 0;
  const std::string text = ping.out();
  for (auto it = std::sregex_iterator(text.begin(), text.end(), line); it != std::sregex_iterator();
       ++it) {
    // One way [us] -> round trip [ms].
    p50.push_back(2e-3 * std::stod((*it)[1]));
    p99.push_back(2e-3 * std::stod((*it)[2]));
    max_ms = std::max(max_ms, 2e-3 * std::stod((*it)[3]));
    count += std::stoull((*it)[4]);
  }
  json r;
  r["rate_hz"] = rate_hz;
  r["size"] = size;
  r["seconds_reported"] = p50.size();
  r["round_trips"] = count;
  r["rtt_p50_ms"] = Percentile(p50, 0.5);
  r["rtt_p99_ms"] = Percentile(p99, 0.5);
  r["rtt_max_ms"] = max_ms;
  r["note"] =
      "medians over ddsperf's 1 s intervals of its per-interval p50 / p99, doubled (ddsperf prints "
      "one way)";
  return r;
}

}  // namespace sleigh::bench
