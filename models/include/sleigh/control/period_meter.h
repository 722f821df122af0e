// Per-period measurements of a running sleigh, phase-aligned with the forcing: windows
// [t0 + k T, t0 + (k+1) T). Fed with samples from Controller::Update (any spacing).
//
// Speed of the period-averaged position (phase independent): with p_k the mean position of
// window k and dtheta the change of the mean heading between windows,
//   v = |p_k - p_{k-1}| / T * (dtheta/2) / sin(dtheta/2),
// i.e. the chord of the averaged path corrected to arc length (exact on a circle, = chord/T on a
// line). The dissertation's (4.8) is the chord of the sleigh itself over one period; on a
// serpentine path it depends on where the period starts (several percent on Fig. 4.2's circle),
// so we report it beside, from the window starts.
#pragma once

#include <cmath>

namespace sleigh::control {

struct PeriodWindow {
  int index = -1;                                       // k; -1 until the first window completes
  double mean_x = 0.0, mean_y = 0.0, mean_theta = 0.0;  // time averages over the window
  double start_x = 0.0, start_y = 0.0;                  // first sample of the window
  double mean_radius = 0.0;                             // mean |p - centre| (if a centre is set)
};

class PeriodMeter {
 public:
  PeriodMeter() = default;
  PeriodMeter(double t0, double period) : t0_(t0), period_(period) {}
  void SetCentre(double cx, double cy) { has_centre_ = true, cx_ = cx, cy_ = cy; }

  // Adds a sample; returns true when it completed a window (then last() is that window).
  bool Add(double t, double x, double y, double theta);

  const PeriodWindow& last() const { return last_; }
  const PeriodWindow& previous() const { return previous_; }
  int completed() const { return completed_; }
  double period() const { return period_; }

  // Between the last two windows; NaN until two windows completed.
  double Speed() const;  // phase independent, see header
  // Speed with the sign of travel: + when the averaged motion points along the mean heading
  // (forward), - when the sleigh backs (the compliant sleigh in its closed well, Fig. 8.4).
  double SignedSpeed() const;
  double ChordSpeed() const;   // (4.8) from the window starts
  double HeadingRate() const;  // [rad/s] change of mean heading per period / T

 private:
  struct Sample {
    double t, x, y, theta;
  };
  void Accumulate(const Sample& a, const Sample& b);  // trapezoid over [a.t, b.t]
  void Close();

  double t0_ = 0.0, period_ = 1.0;
  bool has_centre_ = false;
  double cx_ = 0.0, cy_ = 0.0;
  // running window k = index_, which began at t0 + k T with the sample start_
  int index_ = 0;
  bool have_prev_ = false;
  bool partial_ = false;  // the running window began after its boundary: not reported
  Sample prev_{}, start_{};
  double weight_ = 0.0, sx_ = 0.0, sy_ = 0.0, stheta_ = 0.0, sradius_ = 0.0;
  PeriodWindow last_, previous_;
  int completed_ = 0;
};

}  // namespace sleigh::control
