// Harmonic-balance solve times: the 5-equation forward problem (3.6), the 6-equation speed
// inverse (3.6) + (3.10) and Chapter 4's 11 equations, each cold (from the built-in guess and
// continuation) and warm (from the solution for a 1 % different input, as the controllers'
// outer loop re-plans). Median over many solves; JSON out. Not a test.
#include <cstdio>
#include <vector>

#include <nlohmann/json.hpp>

#include "bench_util.h"
#include "sleigh/control/harmonic_balance.h"

namespace sleigh {
namespace {

struct Timing {
  double median_us = 0.0;
  double iterations = 0.0;  // median Newton iterations
};

template <class Solve>
Timing Measure(int n, Solve solve) {
  std::vector<double> times, iterations;
  for (int i = 0; i < n; ++i) {
    int it = 0;
    times.push_back(1e6 * bench::MedianSeconds(1, [&] { it = solve(i); }));
    iterations.push_back(it);
  }
  return {bench::Median(times), bench::Median(iterations)};
}

nlohmann::json Json(const Timing& t) {
  return {{"median_us", t.median_us}, {"newton_iterations", t.iterations}};
}

}  // namespace
}  // namespace sleigh

int main() {
  using namespace sleigh;
  const models::ViscousParams fig31{};                    // Fig. 3.1
  const models::ViscousParams fig42{1.0, 1.0, 1.0, 1.0};  // Fig. 4.2
  const int n = 300;
  // Inputs vary by +-1 % around the nominal point from solve to solve.
  auto wiggle = [](int i) { return 1.0 + 0.01 * ((i % 7) - 3) / 3.0; };

  const auto fwd0 = control::SolveForward(fig31, 2.0, 1.0);
  const Timing fwd_cold = Measure(n, [&](int i) {
    return control::SolveForward(fig31, 2.0 * wiggle(i), 1.0).report.iterations;
  });
  const Timing fwd_warm = Measure(n, [&](int i) {
    return control::SolveForward(fig31, 2.0 * wiggle(i), 1.0, &fwd0.cycle).report.iterations;
  });

  const auto spd0 = control::SolveSpeed(fig31, 0.2, 1.0);
  const Timing spd_cold = Measure(
      n, [&](int i) { return control::SolveSpeed(fig31, 0.2 * wiggle(i), 1.0).report.iterations; });
  const Timing spd_warm = Measure(n, [&](int i) {
    return control::SolveSpeed(fig31, 0.2 * wiggle(i), 1.0, &spd0).report.iterations;
  });

  const auto phase = control::HeadingPhase::MeanOffset(-0.075);
  const auto ch40 =
      control::SolveTracking(fig42, 0.2, 1.0, -1.0, 0.02, control::SineExpansion::kCubic, phase);
  const Timing ch4_cold = Measure(n / 3, [&](int i) {
    return control::SolveTracking(fig42, 0.2 * wiggle(i), 1.0, -1.0, 0.02,
                                  control::SineExpansion::kCubic, phase)
        .report.iterations;
  });
  const Timing ch4_warm = Measure(n, [&](int i) {
    return control::SolveTracking(fig42, 0.2 * wiggle(i), 1.0, -1.0, 0.02,
                                  control::SineExpansion::kCubic, phase, &ch40)
        .report.iterations;
  });

  const nlohmann::json out{
      {"benchmark", "harmonic_balance"},
      {"solves_per_case", n},
      {"forward_3_6_five_equations", {{"cold", Json(fwd_cold)}, {"warm", Json(fwd_warm)}}},
      {"speed_inverse_six_equations", {{"cold", Json(spd_cold)}, {"warm", Json(spd_warm)}}},
      {"chapter4_circle_eleven_equations", {{"cold", Json(ch4_cold)}, {"warm", Json(ch4_warm)}}}};
  std::printf("%s\n", out.dump(2).c_str());
}
