// Helpers shared by the DDS benchmarks (fleet, latency, memory): the machine's load, a process's
// resident set, percentiles, and ddsperf runs as the transport baseline measured in the same run.
// Every process here is started through sleigh::testing::Process, which refuses to run without
// CYCLONEDDS_URI (the loopback-only config) and ends its children by PID.
#pragma once

#include <sys/types.h>

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace sleigh::bench {

// /proc/loadavg: the 1, 5 and 15 minute load averages, as {"1min": .., "5min": .., "15min": ..}.
nlohmann::json LoadAverage();
double LoadAverage1();

// VmRSS (or another field, e.g. "VmHWM") of /proc/<pid>/status [kB]; -1 when unreadable.
long StatusKb(pid_t pid, const char* field = "VmRSS");

// Percentile p in [0, 1] (nearest rank) of v; 0 for an empty v.
double Percentile(std::vector<double> v, double p);

// Least-squares slope of y over x (units of y per unit of x); 0 with fewer than two points.
double Slope(const std::vector<double>& x, const std::vector<double>& y);

// ddsperf pub -> sub on `domain` for `seconds`: the sub's mean rate over its full seconds
// (first and last dropped) [samples/s], the lost fraction and the payload rate [bytes/s].
// `common` goes to both sides (e.g. "-u" best-effort, "-n" keys); `pub_args` start with "pub".
nlohmann::json DdsPerfThroughput(int domain, const std::vector<std::string>& common,
                                 const std::vector<std::string>& pub_args, double seconds);

// ddsperf ping -> pong on `domain` for `seconds` at `rate_hz` with `size`-byte samples. ddsperf
// prints one-way figures (round trip / 2) per second; this returns round trips [ms]: the
// median over the seconds of each second's p50 and p99, and the largest per-second max.
nlohmann::json DdsPerfPing(int domain, double seconds, int rate_hz, int size);

}  // namespace sleigh::bench
