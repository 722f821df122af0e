#include "sleigh/analysis/psd.h"

#include <unsupported/Eigen/FFT>

#include <algorithm>
#include <cmath>
#include <complex>

#include "sleigh/models/params.h"

namespace sleigh::analysis {

Spectrum WelchPsd(const std::vector<double>& signal, double dt, const WelchOptions& options) {
  using models::ParameterError;
  const long L = static_cast<long>(signal.size());
  if (!(std::isfinite(dt) && dt > 0.0)) throw ParameterError("dt", "must be > 0");
  if (L < 8) throw ParameterError("signal", "needs at least 8 samples");
  for (double v : signal)
    if (!std::isfinite(v)) throw ParameterError("signal", "has a non-finite sample");
  if (options.segment < 8) throw ParameterError("segment", "must be >= 8 samples");
  if (!(options.overlap >= 0.0 && options.overlap < 1.0))
    throw ParameterError("overlap", "must be in [0, 1)");

  const long N = std::min(options.segment, L);
  const long hop = std::max(1L, N - std::lround(options.overlap * N));
  const double fs = 1.0 / dt;
  std::vector<double> window(N);
  double window_power = 0.0;  // sum w_n^2
  for (long i = 0; i < N; ++i) {
    window[i] = 0.5 * (1.0 - std::cos(2.0 * M_PI * i / N));
    window_power += window[i] * window[i];
  }

  Spectrum s;
  s.segment = N;
  s.df = fs / N;
  const long bins = N / 2 + 1;
  s.density.assign(bins, 0.0);
  Eigen::FFT<double> fft;
  std::vector<double> piece(N);
  std::vector<std::complex<double>> X;
  for (long start = 0; start + N <= L; start += hop) {
    double mean = 0.0;
    for (long i = 0; i < N; ++i) mean += signal[start + i];
    mean /= N;
    for (long i = 0; i < N; ++i) piece[i] = window[i] * (signal[start + i] - mean);
    fft.fwd(X, piece);
    for (long j = 0; j < bins; ++j) {
      const bool edge = j == 0 || (N % 2 == 0 && j == N / 2);
      s.density[j] += (edge ? 1.0 : 2.0) * std::norm(X[j]) / (fs * window_power);
    }
    ++s.segments;
  }
  for (double& d : s.density) d /= s.segments;
  for (long j = 0; j < bins; ++j) {
    s.frequency.push_back(j * s.df);
    s.integral += s.density[j] * s.df;
  }
  double mean = 0.0;
  for (double v : signal) mean += v;
  mean /= L;
  for (double v : signal) s.variance += (v - mean) * (v - mean);
  s.variance /= L;
  return s;
}

}  // namespace sleigh::analysis
