// Power spectral density by Welch's method (Figs. 5.12-5.13 of u(t) and Omega(t); any sampled
// column).
//
// The signal x_0..x_(L-1), sampled every dt (fs = 1/dt), is cut into segments of N samples that
// overlap by a fraction o (hop N - round(o N)); each segment has its mean removed, is multiplied
// by the periodic Hann window w_n = (1 - cos(2 pi n / N)) / 2 and transformed (Eigen's FFT),
//   X_j = sum_n w_n x_n exp(-2 pi i j n / N),
// and the one-sided densities are averaged over the segments:
//   S(f_j) = c_j |X_j|^2 / (fs sum_n w_n^2),  f_j = j fs / N,  j = 0..N/2,
// c_j = 2 except at f = 0 and (N even) at Nyquist, where c_j = 1. Unit: [x]^2 / Hz.
// Parseval: sum_j S(f_j) df (df = fs / N) equals, for every segment exactly (DFT Parseval), the
// window-weighted mean square sum w_n^2 x_n^2 / sum w_n^2 of the de-meaned segment, averaged;
// for a stationary signal that is its variance. The integral is returned beside the spectrum.
// The text (Sec. 5.3) used MATLAB's fft of one 5000 s record; Welch trades resolution df for a
// variance-reduced estimate, and N = L is that single periodogram (Hann-windowed).
#pragma once

#include <vector>

namespace sleigh::analysis {

struct WelchOptions {
  long segment = 4096;   // N samples per segment (clipped to the signal's length)
  double overlap = 0.5;  // o in [0, 1)
};

struct Spectrum {
  std::vector<double> frequency;  // [Hz] f_j
  std::vector<double> density;    // [x^2/Hz] S(f_j)
  double df = 0.0;                // [Hz] fs / N
  long segment = 0;               // N used
  long segments = 0;              // number averaged
  double integral = 0.0;          // sum S df [x^2], Parseval's side
  double variance = 0.0;          // [x^2] of the whole signal (about its mean)
};

// Throws models::ParameterError for dt <= 0, fewer than 8 samples, non-finite samples or bad
// options.
Spectrum WelchPsd(const std::vector<double>& signal, double dt, const WelchOptions& options = {});

}  // namespace sleigh::analysis
