// The periodically forced response of a model, measured per forcing period: the speed of the
// period-averaged position, the input energy per period and the efficiency mu of Ch. 7.
//
// Quadratures. QuadratureModel wraps a model and appends, as extra states integrated by CVODE
// with the same error control,
//   W   = int P dt,  P = tau B(q)^T q_dot (Model::InputPower): the work done by the input [J];
//   W+  = int max(P, 0) dt: the positive work, what a drive that cannot take energy back draws;
//   X_i = int x_i dt for every state entry i = 0 .. nx-1,
// so that every per-period value is a difference of quadratures at the period boundaries: no
// sampling error (EfficiencyMeter interpolates linearly only when a boundary falls between two
// samples; MeasureForcedResponse stops the integrator on every boundary).
//
// Windows. With period T = 2 pi / Omega and a first boundary t0, window k is [t0 + k T,
// t0 + (k+1) T). Its mean position p_k = (X_x, X_y) difference / T and mean heading th_k.
// Speed between consecutive windows (as control/period_meter.h, phase independent):
//   v_k = |p_k - p_{k-1}| / T * h / sin h,   h = (th_k - th_{k-1}) / 2,
// the chord of the averaged path corrected to arc length, signed + when the averaged motion
// points along the mean heading (forward), - when the sleigh backs.
// Efficiency (Sec. 7.2):  mu = 1/2 m v_net^2 / E_in,
//   v_net the speed above (the text's "average velocity of the sleigh in the (x, y) plane"),
//   E_in  the input energy per period: the net work W over one period. On a limit cycle it
//         equals the energy dissipated per period. The text does not say net or positive work,
//         nor per period or per unit time: E_pos (the positive work W+ per period) and mu_pos
//         = 1/2 m v_net^2 / E_pos are reported beside, and E_in / T is the mean input power.
//   m     the total mass: 2 T(x) at unit u and zero other velocities (every catalogue model
//         then translates rigidly), i.e. m = 1 in Ch. 7's nondimensional units.
#pragma once

#include <string>
#include <vector>

#include "sleigh/control/periodic.h"
#include "sleigh/models/model.h"
#include "sleigh/sim/integrator.h"

namespace sleigh::analysis {

// A model with the quadratures above appended to its state:
// x_aug = [x (nx); W; W+; X_0..X_{nx-1}].
class QuadratureModel final : public models::Model {
 public:
  explicit QuadratureModel(const models::Model& inner);

  const models::ModelInfo& info() const override { return info_; }
  models::EvalPath path() const override { return inner_.path(); }
  models::ParamMap Params() const override { return inner_.Params(); }
  bool Derivatives(const double* x, double tau, double* xdot, double* lambda) const override;
  double KineticEnergy(const double* x) const override { return inner_.KineticEnergy(x); }
  double PotentialEnergy(const double* x) const override { return inner_.PotentialEnergy(x); }
  double ConstraintVelocity(const double* x) const override { return inner_.ConstraintVelocity(x); }
  double InputPower(const double* x, double tau) const override {
    return inner_.InputPower(x, tau);
  }
  // Not provided for the quadratures (nothing linearizes them): returns false.
  bool StateJacobian(const double*, double, double*, double*) const override { return false; }
  double EnergyGradient(const double* x, double* gradient) const override;
  std::vector<double> DefaultInitialState() const override;

  const models::Model& inner() const { return inner_; }
  int work_index() const { return inner_.nx(); }                   // W
  int positive_work_index() const { return inner_.nx() + 1; }      // W+
  int integral_index(int i) const { return inner_.nx() + 2 + i; }  // X_i
  static constexpr int kQuadratures = 2;                           // W, W+ before the X_i
  // [x0; 0 ...]: the quadratures start at zero.
  std::vector<double> Augment(const std::vector<double>& x0) const;

 private:
  const models::Model& inner_;
  models::ModelInfo info_;
};

// The total mass m = 2 T at unit u, zero other velocities, at the shape of x.
double TotalMass(const models::Model& model, const std::vector<double>& x);

// Per-window measurements from samples of a QuadratureModel's state (any spacing, increasing t).
class EfficiencyMeter {
 public:
  EfficiencyMeter(const QuadratureModel& model, double t0, double period);

  // Adds a sample; true when it completed at least one window.
  bool Add(double t, const double* x_aug);

  int completed() const { return completed_; }
  double period() const { return period_; }
  // Of the last completed window (NaN before one completes; speed before two).
  double InputEnergy() const;          // [J] work of the input over the window
  double PositiveInputEnergy() const;  // [J] positive work over the window
  double Speed() const;                // [m/s] signed v between the last two windows
  double TurnRate() const;             // [rad/s] mean heading change per second between them
  double Efficiency() const;           // mu = 1/2 m v^2 / E_in
  double PositiveEfficiency() const;   // 1/2 m v^2 / E_pos
  // Mean of state entry i over the last window.
  double Mean(int i) const;

 private:
  const QuadratureModel& model_;
  double t0_, period_, mass_ = 0.0;
  int completed_ = 0, next_ = 1;  // next boundary t0 + next_ T
  bool started_ = false;
  double t_prev_ = 0.0;
  std::vector<double> q_prev_;         // quadratures at the previous sample
  std::vector<double> q_boundary_;     // at the last boundary crossed
  std::vector<double> last_, before_;  // window integrals (W, W+, X_i) of the last two windows
};

struct ForcedResponseOptions {
  double settle_time = 0.0;  // [s] simulated before measuring, plus settle_periods T
  int settle_periods = 40;
  int measure_periods = 1;  // N >= 1 windows measured after the settling
  sim::IntegratorOptions integrator;
};

struct ForcedResponse {
  bool ok = false;
  std::string reason;                  // why not
  double t_start = 0.0;                // [s] t_s: measurement over [t_s, t_s + N T]
  double mass = 0.0;                   // m of mu
  double speed = 0.0;                  // v_net, averaged over the N window pairs (signed)
  double input_energy = 0.0;           // E_in, averaged over the N windows
  double efficiency = 0.0;             // mu from the averages
  double positive_input_energy = 0.0;  // E_pos, averaged over the N windows
  double positive_efficiency = 0.0;    // 1/2 m v_net^2 / E_pos
  double turn_rate = 0.0;              // [rad/s] mean over the N windows
  std::vector<double> means;           // every state entry's mean over [t_s, t_s + N T] (nx)
  std::vector<double> final_state;     // x at t_s + N T (nx)
};

// Simulates `model` from x0 (size nx) under `torque` (Validate()d), settles until
// t_s = max(T, settle_time + settle_periods T) and measures windows [t_s + (k-1) T, t_s + k T)
// for k = 0..N (window 0 is the reference for the first speed). Throws ParameterError for bad
// options; an integration fault is reported (ok = false), not thrown.
ForcedResponse MeasureForcedResponse(const models::Model& model,
                                     const control::PeriodicTorque& torque,
                                     const std::vector<double>& x0,
                                     const ForcedResponseOptions& options);

}  // namespace sleigh::analysis
