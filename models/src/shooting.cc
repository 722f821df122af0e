#include "sleigh/control/shooting.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "sleigh/sim/newton.h"

namespace sleigh::control {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kSamplesPerPeriod = 256;

sim::IntegratorOptions ShootingTolerances() {
  sim::IntegratorOptions o;
  o.rtol = 1e-10;
  o.atol = 1e-12;
  o.max_steps_per_call = 200000;
  return o;
}

// Integrates one period from (pose 0, z); false on a fault.
bool PeriodMap(sim::Integrator* integrator, const PeriodicTorque& torque, const double* z,
               double* out) {
  const int nx = integrator->size();
  for (int i = 0; i < nx - 3; ++i)
    if (!std::isfinite(z[i])) return false;  // Reset would throw; Newton shortens the step
  std::vector<double> x(nx, 0.0);
  std::copy(z, z + nx - 3, x.begin() + 3);
  integrator->Reset(0.0, x);
  auto tau = [&torque](double t, const double*) { return torque(t); };
  if (!integrator->AdvanceTo(2.0 * kPi / torque.Omega, tau).ok()) return false;
  std::copy(integrator->state() + 3, integrator->state() + nx, out);
  return true;
}

}  // namespace

PeriodicOrbit FindPeriodicOrbit(const models::Model& model, const PeriodicTorque& torque,
                                const std::vector<double>& guess, int transient_periods) {
  PeriodicOrbit orbit;
  const int nx = model.nx(), nz = nx - 3;
  const double T = 2.0 * kPi / torque.Omega;
  sim::Integrator integrator(model, ShootingTolerances());
  // Transient: start from the guess, keep the reduced state at whole periods.
  std::vector<double> z(guess.begin() + 3, guess.end()), next(nz);
  for (int k = 0; k < transient_periods; ++k) {
    if (!PeriodMap(&integrator, torque, z.data(), next.data())) {
      orbit.report.message = "the forced response failed to integrate during the transient";
      return orbit;
    }
    z = next;
  }
  // Newton on Phi_T(z) - z.
  sim::ResidualFn residual = [&](const double* zz, double* f, double*) {
    std::vector<double> image(nz);
    if (!PeriodMap(&integrator, torque, zz, image.data())) return false;
    for (int i = 0; i < nz; ++i) f[i] = image[i] - zz[i];
    return true;
  };
  sim::NewtonOptions options;
  options.residual_tolerance = 1e-8;
  const sim::NewtonResult r = sim::SolveNewton(residual, &z, false, options);
  orbit.z = z;
  orbit.report.converged = r.converged;
  orbit.report.iterations = r.iterations;
  orbit.report.residual = r.residual_norm;
  if (!r.converged) {
    orbit.report.message =
        "no periodic orbit (the response may be quasi-periodic or chaotic): " + r.reason;
    return orbit;
  }
  // Speed and turn rate from two periods on the orbit.
  std::vector<double> x(nx, 0.0);
  std::copy(z.begin(), z.end(), x.begin() + 3);
  integrator.Reset(0.0, x);
  PeriodMeter meter(0.0, T);
  auto tau = [&torque](double t, const double*) { return torque(t); };
  meter.Add(0.0, 0.0, 0.0, 0.0);
  for (int j = 1; j <= 2 * kSamplesPerPeriod + 1; ++j) {
    const double t = j * T / kSamplesPerPeriod;
    if (!integrator.AdvanceTo(t, tau).ok()) {
      orbit.report.converged = false;
      orbit.report.message = "the periodic orbit failed to integrate";
      return orbit;
    }
    meter.Add(t, integrator.state()[0], integrator.state()[1], integrator.state()[2]);
  }
  orbit.speed = meter.SignedSpeed();
  orbit.turn_rate = meter.HeadingRate();
  return orbit;
}

ShootingSpeedPlan SolveSpeedByShooting(const models::Model& model, double speed, double Omega,
                                       Wave wave) {
  models::RequirePositive("speed", speed);
  models::RequirePositive("Omega", Omega);
  ShootingSpeedPlan plan;
  if (!model.actuated())
    throw models::ParameterError("goal", "model '" + model.info().id + "' has no actuator");
  std::vector<double> guess = model.DefaultInitialState();
  PeriodicTorque torque;
  torque.Omega = Omega;
  torque.wave = wave;
  auto speed_at = [&](double A, PeriodicOrbit* orbit, int transient) {
    torque.A = A;
    *orbit = FindPeriodicOrbit(model, torque, guess, transient);
    if (orbit->report.converged) {
      guess.assign(model.nx(), 0.0);
      std::copy(orbit->z.begin(), orbit->z.end(), guess.begin() + 3);
    }
    return orbit->report.converged ? orbit->speed : NAN;
  };
  // Bracket: v(lo) < speed <= v(hi), growing A by 1.6 from a small amplitude (up to ~1e6).
  double lo = 0.0, v_lo = 0.0, hi = 0.05, v_hi = NAN, peak = 0.0;
  PeriodicOrbit orbit;
  for (int k = 0; k < 36; ++k) {
    v_hi = speed_at(hi, &orbit, k == 0 ? 60 : 20);
    if (std::isnan(v_hi)) {
      plan.report.message = "no periodic response at A = " + models::FormatValue(hi) +
                            " before reaching " + models::FormatValue(speed) + " m/s (" +
                            orbit.report.message + ")";
      return plan;
    }
    if (v_hi >= speed) break;
    peak = std::max(peak, v_hi);
    if (peak > 0.0 && v_hi < 0.5 * peak) {  // well past a forward maximum below the target
      plan.report.message = "speed " + models::FormatValue(speed) +
                            " m/s is beyond reach at Omega = " + models::FormatValue(Omega) +
                            " (the forward speed peaks near " + models::FormatValue(peak) + " m/s)";
      return plan;
    }
    lo = hi, v_lo = v_hi;
    hi *= 1.6;
  }
  if (!(v_hi >= speed)) {
    plan.report.message = "speed not reached within the amplitude search";
    return plan;
  }
  // Illinois iteration on v(A) - speed. f_lo, f_hi are the (possibly halved) values that place
  // the next point; v_at_lo, v_at_hi are the true speeds, used to stop.
  double f_lo = v_lo - speed, f_hi = v_hi - speed, A = hi;
  double v_at_lo = v_lo, v_at_hi = v_hi;
  const double tol = 1e-4 * speed;
  int side = 0, iterations = 0;
  PeriodicOrbit at_lo, at_hi = orbit;
  for (; iterations < 60; ++iterations) {
    if (std::abs(v_at_hi - speed) <= tol || std::abs(v_at_lo - speed) <= tol) break;
    if (hi - lo <= 1e-9 * hi) {
      plan.report.message =
          "the speed jumps from " + models::FormatValue(v_at_lo) + " to " +
          models::FormatValue(v_at_hi) + " m/s at A = " + models::FormatValue(hi) +
          " (a bifurcation of the forced response): " + models::FormatValue(speed) +
          " m/s is not attainable there";
      return plan;
    }
    A = (lo * f_hi - hi * f_lo) / (f_hi - f_lo);
    const double v = speed_at(A, &orbit, 10);
    if (std::isnan(v)) {
      plan.report.message = "no periodic response at A = " + models::FormatValue(A);
      return plan;
    }
    const double f = v - speed;
    if (f * f_hi > 0.0) {
      hi = A, f_hi = f, v_at_hi = v, at_hi = orbit;
      if (side == -1) f_lo *= 0.5;
      side = -1;
    } else {
      lo = A, f_lo = f, v_at_lo = v, at_lo = orbit;
      if (side == 1) f_hi *= 0.5;
      side = 1;
    }
  }
  const bool use_hi = std::abs(v_at_hi - speed) <= std::abs(v_at_lo - speed);
  plan.A = use_hi ? hi : lo;
  plan.orbit = use_hi ? at_hi : at_lo;
  if (!(std::abs(plan.orbit.speed - speed) <= tol)) {
    plan.report.message =
        "the amplitude search did not reach " + models::FormatValue(speed) + " m/s";
    return plan;
  }
  if (lo > 0.0 && v_at_lo > 0.0 && v_at_hi > 0.0 && hi > lo)
    plan.log_slope = std::log(v_at_hi / v_at_lo) / std::log(hi / lo);
  if (!std::isfinite(plan.log_slope) || plan.log_slope <= 0.1) plan.log_slope = 2.0;
  plan.report.converged = true;
  plan.report.iterations = iterations;
  plan.report.residual = std::abs(plan.orbit.speed - speed);
  return plan;
}

namespace {

ShootingSpeedPlan PlanSpeed(const models::Model& model, const SpeedHeadingGoal& goal) {
  if (IsSet(goal.heading))
    throw models::ParameterError("heading",
                                 "heading control is available for the viscous sleigh only; "
                                 "give a speed alone for model '" +
                                     model.info().id + "'");
  ShootingSpeedPlan plan = SolveSpeedByShooting(model, goal.speed, goal.Omega);
  if (!plan.report.converged) throw models::ParameterError("speed", plan.report.message);
  return plan;
}

}  // namespace

ShootingSpeedController::ShootingSpeedController(const models::Model& model,
                                                 const SpeedHeadingGoal& goal, double t0,
                                                 OuterLoop loop)
    : ShootingSpeedController(goal, t0, loop, PlanSpeed(model, goal)) {}

ShootingSpeedController::ShootingSpeedController(const SpeedHeadingGoal& goal, double t0,
                                                 OuterLoop loop, ShootingSpeedPlan plan)
    : goal_(goal),
      t0_(t0),
      loop_(loop),
      plan_(std::move(plan)),
      A_(plan_.A),
      meter_(t0, 2.0 * kPi / goal.Omega) {}

std::unique_ptr<Controller> ShootingSpeedController::Restart(double) const {
  // The constructor is private: no make_unique.
  return std::unique_ptr<Controller>(new ShootingSpeedController(goal_, t0_, loop_, plan_));
}

double ShootingSpeedController::Torque(double t, const double*) const {
  return A_ * std::sin(goal_.Omega * (t - t0_));
}

bool ShootingSpeedController::Update(double t, const double* x) {
  if (!meter_.Add(t, x[0], x[1], x[2]) || !loop_.enabled ||
      meter_.completed() < loop_.warmup_periods)
    return false;
  const double v = meter_.SignedSpeed();
  if (!std::isfinite(v)) return false;
  const double e = (v - goal_.speed) / goal_.speed;
  const double factor = std::clamp(1.0 - loop_.gain * e / plan_.log_slope, 0.8, 1.25);
  A_ = std::clamp(A_ * factor, plan_.A * (1.0 - loop_.max_relative),
                  plan_.A * (1.0 + loop_.max_relative));
  return true;
}

ControllerStatus ShootingSpeedController::Status() const {
  ControllerStatus s;
  s.kind = "speed_heading";
  s.method = "shooting";
  s.solved = true;
  s.A = A_;
  s.Omega = goal_.Omega;
  s.plan = {{"A_plan", plan_.A},
            {"orbit_speed", plan_.orbit.speed},
            {"orbit_turn_rate", plan_.orbit.turn_rate},
            {"log_slope", plan_.log_slope}};
  for (size_t i = 0; i < plan_.orbit.z.size(); ++i)
    s.plan.push_back({"z" + std::to_string(i), plan_.orbit.z[i]});
  s.measured_speed = meter_.SignedSpeed();
  if (meter_.completed() > 0) s.mean_heading = meter_.last().mean_theta;
  if (std::isfinite(s.measured_speed))
    s.speed_error = (s.measured_speed - goal_.speed) / goal_.speed;
  s.converged = std::isfinite(s.speed_error) && std::abs(s.speed_error) < 0.02;
  return s;
}

}  // namespace sleigh::control
