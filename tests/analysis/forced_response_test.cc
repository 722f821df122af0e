// The efficiency of Ch. 7 (analysis/forced_response.h) on a hand-computed case, the meter on
// sampled data, and the sweep's grid (analysis/sweep.h).
#include <gtest/gtest.h>

#include <cmath>

#include "sleigh/analysis/forced_response.h"
#include "sleigh/analysis/sweep.h"

namespace sleigh {
namespace {

// Hand-computed case: the viscous sleigh on its circle under the constant torque tau (the
// "periodic" torque with A = 0; Omega only sets the period T = 2 pi / Omega of the windows).
// From equilibrium_test.cc: w^3 = tau c / (m^2 b^2), u = m b w^2 / c, and C moves at
// speed V = sqrt(u^2 + b^2 w^2) on a circle of radius R = V / w.
//  * E_in: the input power tau B^T q_dot = tau w is constant, so E_in = tau w T.
//  * v_net: the mean of R e^{i w t} over a window of length T is R e^{i w (t0 + T/2)} sinc,
//    sinc = sin(w T / 2) / (w T / 2); consecutive window means are a chord 2 R sinc sin(w T / 2)
//    apart and their mean headings differ by w T, so the arc-corrected speed is
//    v_net = chord * (w T / 2) / sin(w T / 2) / T = R w sinc = V sinc.
//  * mu = 1/2 m v_net^2 / E_in.
// With m = 1.7 (not 1, so that the mass in mu is checked), I = 1.5, b = 1, c = 0.5, tau = 1 and
// Omega = 2 (w T = 2 pi w / 2 ~ 3.0 rad per window).
// Tolerance: CVODE at rtol 1e-10 on quadratures of O(1-10): 1e-7 relative.
TEST(ForcedResponse, EfficiencyOnTheViscousCircleByHand) {
  const double m = 1.7, c = 0.5, b = 1.0, tau = 1.0, Omega = 2.0;
  const auto model = models::MakeModel("viscous", {{"m", m}, {"c", c}});
  const double w = std::cbrt(tau * c / (m * m * b * b)), u = m * b * w * w / c;
  const double T = 2.0 * M_PI / Omega, V = std::hypot(u, b * w), half = 0.5 * w * T;
  const double v_net = V * std::sin(half) / half, E_in = tau * w * T;
  const double mu = 0.5 * m * v_net * v_net / E_in;

  control::PeriodicTorque torque;
  torque.A = 0.0;
  torque.tau0 = tau;
  torque.Omega = Omega;
  analysis::ForcedResponseOptions options;
  options.settle_periods = 1;
  options.measure_periods = 3;
  options.integrator.rtol = 1e-10;
  options.integrator.atol = 1e-12;
  std::vector<double> x0(model->nx(), 0.0);
  x0[model->IndexOf("u")] = u;
  x0[model->IndexOf("omega")] = w;
  const analysis::ForcedResponse r = analysis::MeasureForcedResponse(*model, torque, x0, options);
  ASSERT_TRUE(r.ok) << r.reason;
  EXPECT_NEAR(r.mass, m, 1e-12);
  EXPECT_NEAR(r.input_energy, E_in, 1e-7 * E_in);
  EXPECT_NEAR(r.speed, v_net, 1e-7 * v_net);
  EXPECT_NEAR(r.efficiency, mu, 1e-7 * mu);
  // P = tau w > 0 throughout: the positive work is all the work.
  EXPECT_NEAR(r.positive_input_energy, E_in, 1e-7 * E_in);
  EXPECT_NEAR(r.positive_efficiency, mu, 1e-7 * mu);
  EXPECT_NEAR(r.turn_rate, w, 1e-7 * w);
  EXPECT_NEAR(r.means[model->IndexOf("u")], u, 1e-7 * u);
  EXPECT_NEAR(r.t_start, T, 1e-12);
}

// The total mass of mu for the nondimensional Ch. 7 sleighs and the Kresling sleigh.
TEST(ForcedResponse, TotalMass) {
  for (const auto& [id, mass] : std::vector<std::pair<std::string, double>>{
           {"one_link", 1.0}, {"two_link", 1.0}, {"kresling", 1.0}, {"compliant", 3.0}}) {
    const auto model = models::MakeModel(id);
    EXPECT_NEAR(analysis::TotalMass(*model, model->DefaultInitialState()), mass, 1e-12) << id;
  }
}

// The meter on samples (as simulate --efficiency and track --efficiency feed it) equals the
// boundary-exact measurement when the samples fall on the boundaries, and is close to it
// (linear interpolation of the quadratures, error O(dt^2)) when they do not.
TEST(ForcedResponse, MeterOnSamplesMatchesTheMeasurement) {
  const auto model = models::MakeModel("one_link");
  control::PeriodicTorque torque;
  torque.A = 20.0;
  torque.Omega = 5.0;
  torque.wave = control::Wave::kCos;
  analysis::ForcedResponseOptions options;
  options.settle_periods = 30;
  options.integrator.rtol = 1e-10;
  options.integrator.atol = 1e-12;
  const auto x0 = model->DefaultInitialState();
  const auto r = analysis::MeasureForcedResponse(*model, torque, x0, options);
  ASSERT_TRUE(r.ok);
  ASSERT_GT(r.input_energy, 0.0);
  const double T = 2.0 * M_PI / torque.Omega;
  for (const double samples : {64.0, 50.0, 36.7}) {
    const analysis::QuadratureModel quad(*model);
    sim::Integrator integrator(quad, options.integrator);
    integrator.Reset(0.0, quad.Augment(x0));
    analysis::EfficiencyMeter meter(quad, 0.0, T);
    meter.Add(0.0, integrator.state());
    auto tau = [&torque](double t, const double*) { return torque(t); };
    const double dt = T / samples;
    for (int k = 1; meter.completed() < options.settle_periods + 1; ++k) {
      ASSERT_TRUE(integrator.AdvanceTo(k * dt, tau).ok());
      meter.Add(k * dt, integrator.state());
    }
    // windows [0, T), .., [30 T, 31 T): the last two are the measurement's
    ASSERT_EQ(meter.completed(), options.settle_periods + 1);
    // 64 and 50 samples per period land on the boundaries: both runs differ only by CVODE's
    // error (rtol 1e-10), amplified at most ~100x in differences of window means -> 1e-7.
    // 36.7 samples: the boundaries fall between samples and the quadratures are interpolated
    // linearly over dt = T/36.7, an error ~ dt^2 max|P'| / 8 per boundary, ~1e-4 of E_in here.
    const double tol = samples < 40.0 ? 2e-3 : 1e-7;
    EXPECT_NEAR(meter.InputEnergy(), r.input_energy, tol * r.input_energy) << samples;
    EXPECT_NEAR(meter.Speed(), r.speed, tol * std::abs(r.speed)) << samples;
    EXPECT_NEAR(meter.Efficiency(), r.efficiency, 2.0 * tol * r.efficiency) << samples;
    // W+ integrates max(P, 0), which has a kink at every sign change of P: there CVODE's error
    // estimate loses its order, and two runs with different step sequences differ by ~1e-6.
    EXPECT_NEAR(meter.PositiveInputEnergy(), r.positive_input_energy,
                std::max(tol, 1e-5) * r.positive_input_energy)
        << samples;
  }
  // The forced one-link sleigh's rotor takes energy back for part of each period: the positive
  // work exceeds the net work (by 21 % here: 19.17 vs 15.90 per period).
  EXPECT_GT(r.positive_input_energy, 1.1 * r.input_energy);
}

TEST(Sweep, GridOrderColumnsAndDeterminism) {
  analysis::SweepSpec spec;
  spec.model_id = "viscous";
  spec.torque.wave = control::Wave::kCos;
  spec.axes = {{"A", {1.0, 2.0}}, {"Omega", {0.5, 1.0, 2.0}}};
  spec.means = {"u"};
  spec.response.settle_periods = 5;
  analysis::Validate(spec);
  EXPECT_EQ(analysis::PointCount(spec), 6u);
  EXPECT_EQ(analysis::PointValues(spec, 4), (std::vector<double>{2.0, 1.0}));  // last axis fastest
  const std::vector<std::string> columns{"index", "A",     "Omega",  "ok",        "v_net", "E_in",
                                         "mu",    "E_pos", "mu_pos", "turn_rate", "mean_u"};
  EXPECT_EQ(analysis::SweepColumns(spec), columns);
  const auto row = analysis::EvaluatePoint(spec, 4);
  ASSERT_EQ(row.size(), columns.size());
  EXPECT_EQ(row[0], 4.0);
  EXPECT_EQ(row[3], 1.0);
  EXPECT_GT(row[5], 0.0);
  EXPECT_EQ(analysis::EvaluatePoint(spec, 4),
            row);  // bit-identical: a point depends on nothing else

  spec.axes.push_back({"init.omega2", {0.0}});
  EXPECT_THROW(analysis::Validate(spec), models::ParameterError);
  spec.axes.back() = {"param.c", {-1.0}};
  EXPECT_THROW(analysis::Validate(spec),
               models::ParameterError);  // the first point cannot be built
  spec.axes.back() = {"frobnicate", {1.0}};
  EXPECT_THROW(analysis::Validate(spec), models::ParameterError);
}

// A point whose parameters are invalid is a failed row, not a failed sweep.
TEST(Sweep, InvalidPointIsAFailedRow) {
  analysis::SweepSpec spec;
  spec.model_id = "viscous";
  spec.torque.A = 1.0;
  spec.axes = {{"param.c", {0.5, -1.0, 0.7}}};
  spec.response.settle_periods = 2;
  const auto row = analysis::EvaluatePoint(spec, 1);
  EXPECT_EQ(row[2], 0.0);
  EXPECT_TRUE(std::isnan(row[3]));
}

}  // namespace
}  // namespace sleigh
