// Welch power spectral density of known signals: a sine's peak at its frequency, Parseval (the
// integral of the density equals the variance), white noise's flat level.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "sleigh/analysis/psd.h"
#include "sleigh/models/params.h"

namespace sleigh {
namespace {

std::vector<double> Sine(long L, double dt, double A, double f, double phase, double offset) {
  std::vector<double> x(L);
  for (long i = 0; i < L; ++i) x[i] = offset + A * std::sin(2.0 * M_PI * f * i * dt + phase);
  return x;
}

long PeakBin(const analysis::Spectrum& s) {
  return std::max_element(s.density.begin(), s.density.end()) - s.density.begin();
}

// A sine on a bin, f0 = k fs / N with 2 <= k <= N/2 - 2: every segment holds whole periods, so
// its mean is the offset, and sum w_n^2 cos(2 omega n) = 0 exactly (w^2 has harmonics 0, 1, 2 of
// 2 pi / N only), so the integral is A^2 / 2 to round-off (1e-12 relative over 16 segments of
// 1024 FFT sums), and all of it sits in bins k-2..k+2 (Hann's main lobe).
TEST(Psd, SineOnABinIntegratesToItsVariance) {
  const double dt = 0.05, A = 1.7;
  const long N = 1024, k = 37;
  const double f0 = k / (N * dt);
  const auto s = analysis::WelchPsd(Sine(8 * N, dt, A, f0, 0.4, 3.0), dt, {N, 0.5});
  EXPECT_EQ(s.segment, N);
  EXPECT_EQ(s.segments, 15);  // (8N - N) / (N/2) + 1
  EXPECT_NEAR(s.df, 1.0 / (N * dt), 1e-15);
  EXPECT_EQ(PeakBin(s), k);
  EXPECT_NEAR(s.frequency[PeakBin(s)], f0, 1e-12);
  EXPECT_NEAR(s.integral, A * A / 2.0, 1e-12 * A * A);
  EXPECT_NEAR(s.variance, A * A / 2.0, 1e-12 * A * A);
  double lobe = 0.0;
  for (long j = k - 2; j <= k + 2; ++j) lobe += s.density[j] * s.df;
  EXPECT_NEAR(lobe, s.integral, 1e-12 * A * A);
}

// Off a bin (f0 = 1.2345 Hz, fs = 20 Hz, N = 2048, the bin nearest f0 is 126.4 bins): the peak
// is the nearest bin, within df / 2 of f0. Parseval: a segment's windowed mean square of the
// de-meaned sine is A^2/2 + m^2 up to the window's leakage at f0 and 2 f0 (Hann^2's transform
// falls as bins^-5: < 1e-10 at 126 bins), with m the sine's mean over the segment,
// |m| <= A / (N sin(pi f0 dt)) = 2.5e-3 A: the integral is A^2/2 within 6.3e-6 A^2, bound 1e-5.
// The whole record's variance: |sum cos(2 omega n)| / (2 L) <= 1 / (2 L sin(omega dt)) = 3.2e-5.
TEST(Psd, SineOffABinPeaksAtTheNearestBin) {
  const double dt = 0.05, A = 0.8, f0 = 1.2345;
  const long N = 2048;
  const auto s = analysis::WelchPsd(Sine(20 * N, dt, A, f0, 1.1, -0.5), dt, {N, 0.5});
  EXPECT_LE(std::abs(s.frequency[PeakBin(s)] - f0), s.df / 2.0);
  EXPECT_NEAR(s.integral, A * A / 2.0, 1e-5 * A * A);
  EXPECT_NEAR(s.variance, A * A / 2.0, 1e-4 * A * A);
}

// Gaussian white noise, sigma = 1, fs = 10 Hz, fixed seed: the one-sided density is flat at
// 2 sigma^2 / fs = 0.2 /Hz and integrates to sigma^2. Each Hann segment's windowed mean square
// has standard deviation sqrt(2 sum w^4) / sum w^2 = sqrt(3.89 / N); over K = 127 half-overlapped
// segments (counted as K/2 independent, conservatively) the integral's is sqrt(3.89 / N / 63),
// 0.0077 for N = 1024: 4 sigma = 0.031. The noise itself is sigma^2 to sqrt(2 / L) = 0.0055.
TEST(Psd, WhiteNoiseIsFlatAndIntegratesToItsVariance) {
  const double dt = 0.1;
  const long N = 1024, L = 64 * N;
  std::mt19937 rng(20261219);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<double> x(L);
  for (double& v : x) v = normal(rng);
  const auto s = analysis::WelchPsd(x, dt, {N, 0.5});
  EXPECT_EQ(s.segments, 127);
  EXPECT_NEAR(s.integral, 1.0, 0.031 + 4 * 0.0055);
  EXPECT_NEAR(s.integral, s.variance, 0.031);
  // The band 1-4 Hz (307 bins): its mean density is 0.2 to well under 4 sigma (each bin's
  // relative spread sqrt(1/63) = 0.13, the band's /sqrt(307 / 2): 0.011 -> 4 sigma 0.045 * 0.2).
  double sum = 0.0;
  long bins = 0;
  for (size_t j = 0; j < s.frequency.size(); ++j)
    if (s.frequency[j] >= 1.0 && s.frequency[j] <= 4.0) sum += s.density[j], ++bins;
  EXPECT_NEAR(sum / bins, 0.2, 0.045 * 0.2);
}

// A segment longer than the signal is the single Hann periodogram (what MATLAB's fft of one record
// is, but windowed).
TEST(Psd, LongSegmentIsOnePeriodogram) {
  const auto s = analysis::WelchPsd(Sine(1000, 0.01, 1.0, 5.0, 0.0, 0.0), 0.01, {1 << 20, 0.5});
  EXPECT_EQ(s.segment, 1000);
  EXPECT_EQ(s.segments, 1);
  EXPECT_EQ(s.frequency.size(), 501u);
  EXPECT_NEAR(s.frequency[PeakBin(s)], 5.0, 1e-12);
}

TEST(Psd, RejectsBadInput) {
  const std::vector<double> x(100, 1.0);
  EXPECT_THROW(analysis::WelchPsd(x, 0.0), models::ParameterError);
  EXPECT_THROW(analysis::WelchPsd({1.0, 2.0}, 0.1), models::ParameterError);
  EXPECT_THROW(analysis::WelchPsd(x, 0.1, {4, 0.5}), models::ParameterError);
  EXPECT_THROW(analysis::WelchPsd(x, 0.1, {64, 1.0}), models::ParameterError);
  std::vector<double> bad = x;
  bad[3] = std::nan("");
  EXPECT_THROW(analysis::WelchPsd(bad, 0.1), models::ParameterError);
}

}  // namespace
}  // namespace sleigh
