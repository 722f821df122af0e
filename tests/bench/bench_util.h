// Small helpers for the benchmarks: wall-clock timing with repetitions, medians.
#pragma once

#include <algorithm>
#include <chrono>
#include <vector>

namespace sleigh::bench {

// Runs f() `repeats` times and returns the median wall time in seconds.
template <class F>
double MedianSeconds(int repeats, F f) {
  std::vector<double> times;
  for (int i = 0; i < repeats; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    times.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  std::sort(times.begin(), times.end());
  return times[times.size() / 2];
}

inline double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

}  // namespace sleigh::bench
