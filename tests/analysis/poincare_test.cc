// Poincare maps of periodic orbits: the section's points are a fixed point of the map and the
// return time is the period.
#include <gtest/gtest.h>

#include <cmath>

#include "sleigh/analysis/poincare.h"
#include "sleigh/control/periodic.h"
#include "sleigh/models/model.h"

namespace sleigh {
namespace {

// A balanced rotor (a = 0) decouples: the sleigh moving straight (Omega = 0) keeps u, and the
// rotor spins at its constant omega, so delta = -omega t and Sigma_2pi = {delta = 2 n pi} is
// crossed downwards every 2 pi / omega exactly, always at the same (u, Omega, omega).
TEST(Poincare, BalancedRotorIsAFixedPointWithThePeriodAsReturnTime) {
  const auto model = models::MakeModel(
      "passive_rotor", {{"m_c", 0.9}, {"I_c", 0.1}, {"m_r", 0.1}, {"I_r", 2e-3}, {"a", 0.0}});
  const double u0 = 0.3, omega0 = 1.7, period = 2.0 * M_PI / omega0;
  const auto x0 =
      models::InitialState(*model, {{"u", u0}, {"Omega", 0.0}, {"omega", omega0}, {"delta", 0.5}});
  analysis::Section section;
  section.coordinate = model->IndexOf("delta");
  section.value = 0.0;
  section.period = 2.0 * M_PI;
  section.crossing = analysis::Crossing::kDecreasing;
  analysis::PoincareOptions options;
  options.t_end = 101.5 * period;  // ~100 turns: delta winds to -630 rad
  options.integrator.rtol = 1e-10;
  options.integrator.atol = 1e-12;
  const auto r = analysis::PoincareMap(*model, x0, section, options);
  // delta = 0.5 - omega0 t crosses 0, -2 pi, ...: the first at t = 0.5 / omega0, then one per
  // period, 101 in all before 101.5 periods.
  ASSERT_EQ(r.points.size(), 102u);
  EXPECT_TRUE(std::isnan(r.points[0].return_time));
  EXPECT_NEAR(r.points[0].t, 0.5 / omega0, 1e-9);
  const int iu = model->IndexOf("u"), iO = model->IndexOf("Omega"), iw = model->IndexOf("omega");
  const int id = model->IndexOf("delta");
  for (size_t n = 1; n < r.points.size(); ++n) {
    const auto& p = r.points[n];
    EXPECT_EQ(p.direction, -1);
    // Return time: CVODE locates roots to ~1e-14 s here; the angle's own error after 600 rad at
    // rtol 1e-10 is ~1e-9 rad, i.e. ~1e-9 s at omega = 1.7. 1e-8 s bounds both.
    EXPECT_NEAR(p.return_time, period, 1e-8) << "n = " << n;
    // The fixed point: u, Omega, omega exact constants of this motion (integration error only).
    EXPECT_NEAR(p.x[iu], u0, 1e-9);
    EXPECT_NEAR(p.x[iO], 0.0, 1e-9);
    EXPECT_NEAR(p.x[iw], omega0, 1e-9);
    EXPECT_NEAR(std::remainder(p.x[id], 2.0 * M_PI), 0.0, 1e-8);
  }
}

// The same orbit seen in both directions and on the quarter sheets Sigma_pi/2: four crossings
// per turn a quarter period apart; a transient drops the early ones and sets the first return
// time from the last crossing before it.
TEST(Poincare, QuarterSectionsAndTransient) {
  const auto model = models::MakeModel(
      "passive_rotor", {{"m_c", 0.9}, {"I_c", 0.1}, {"m_r", 0.1}, {"I_r", 2e-3}, {"a", 0.0}});
  const double omega0 = 1.0, period = 2.0 * M_PI / omega0;
  const auto x0 =
      models::InitialState(*model, {{"u", 0.2}, {"Omega", 0.0}, {"omega", omega0}, {"delta", 0.1}});
  analysis::Section section;
  section.coordinate = model->IndexOf("delta");
  section.period = M_PI / 2.0;
  section.crossing = analysis::Crossing::kBoth;
  analysis::PoincareOptions options;
  options.transient = 3.0 * period;
  options.t_end = 8.0 * period;
  const auto r = analysis::PoincareMap(*model, x0, section, options);
  ASSERT_EQ(r.points.size(), 20u);  // 5 turns after the transient, 4 sheets each
  for (const auto& p : r.points) {
    EXPECT_EQ(p.direction, -1);
    EXPECT_NEAR(p.return_time, period / 4.0, 1e-7);
    EXPECT_GE(p.t, options.transient);
  }
  analysis::Section up = section;
  up.crossing = analysis::Crossing::kIncreasing;
  EXPECT_TRUE(analysis::PoincareMap(*model, x0, up, options).points.empty());
  options.max_points = 3;
  EXPECT_EQ(analysis::PoincareMap(*model, x0, section, options).points.size(), 3u);
}

// A forced limit cycle: the viscous sleigh under tau = A sin(Omega t) settles on a cycle of
// period 2 pi / Omega on which omega crosses 0 upwards once per period (omega has odd harmonics
// of Omega only). After the transient the points are a fixed point of the map and the return
// time is the forcing period; a non-periodic section (period 0) uses g = omega - 0.
TEST(Poincare, ForcedLimitCycleIsAFixedPoint) {
  const auto model = models::MakeModel("viscous");
  control::PeriodicTorque torque;
  torque.A = 2.0;
  torque.Omega = 1.0;
  const double period = 2.0 * M_PI / torque.Omega;
  analysis::Section section;
  section.coordinate = model->IndexOf("omega");
  section.crossing = analysis::Crossing::kIncreasing;
  analysis::PoincareOptions options;
  options.transient = 300.0;  // the cycle attracts at ~c/m = 1 / s (Ch. 3): e^-300 is gone
  options.t_end = 300.0 + 20.5 * period;
  options.integrator.rtol = 1e-10;
  options.integrator.atol = 1e-12;
  const auto tau = [&torque](double t, const double*) { return torque(t); };
  const auto r = analysis::PoincareMap(*model, model->DefaultInitialState(), section, options, tau);
  ASSERT_GE(r.points.size(), 20u);
  const int iu = model->IndexOf("u");
  for (size_t n = 1; n < r.points.size(); ++n) {
    // The cycle is reached to e^-300; integration error ~1e-9.
    EXPECT_NEAR(r.points[n].return_time, period, 1e-8);
    EXPECT_NEAR(r.points[n].x[iu], r.points[0].x[iu], 1e-8);
    // CVODE places the root within 100 unit round-offs of max(t, h) ~ 430 s: 5e-12 s, so omega
    // is within |omega_dot| 5e-12 ~ 1e-11 of the section (omega_dot ~ A / I = 2): bound 3e-11.
    EXPECT_NEAR(r.points[n].x[section.coordinate], 0.0, 3e-11);
  }
}

// Starting exactly on a sheet (delta = 0 on Sigma_2pi, as Fig. 5.2's state does) is not a
// crossing, and the next sheets are still found: the first point is delta = -2 pi one period on.
TEST(Poincare, StartOnASheetIsNotACrossing) {
  const auto model = models::MakeModel(
      "passive_rotor", {{"m_c", 0.9}, {"I_c", 0.1}, {"m_r", 0.1}, {"I_r", 2e-3}, {"a", 0.0}});
  const double omega0 = 2.0, period = 2.0 * M_PI / omega0;
  const auto x0 =
      models::InitialState(*model, {{"u", 0.1}, {"Omega", 0.0}, {"omega", omega0}, {"delta", 0.0}});
  analysis::Section section;
  section.coordinate = model->IndexOf("delta");
  section.period = 2.0 * M_PI;
  section.crossing = analysis::Crossing::kBoth;
  analysis::PoincareOptions options;
  options.t_end = 10.5 * period;
  const auto r = analysis::PoincareMap(*model, x0, section, options);
  ASSERT_EQ(r.points.size(), 10u);
  EXPECT_NEAR(r.points[0].t, period, 1e-8);
  EXPECT_NEAR(r.points[0].x[section.coordinate], -2.0 * M_PI, 1e-8);
  EXPECT_NEAR(r.points[9].return_time, period, 1e-8);
}

TEST(Poincare, RejectsBadSectionsAndOptions) {
  const auto model = models::MakeModel("chaplygin");
  const auto x0 = model->DefaultInitialState();
  analysis::Section s;
  analysis::PoincareOptions o;
  s.coordinate = 7;
  EXPECT_THROW(analysis::PoincareMap(*model, x0, s, o), models::ParameterError);
  s.coordinate = 3;
  s.period = -1.0;
  EXPECT_THROW(analysis::PoincareMap(*model, x0, s, o), models::ParameterError);
  s.period = 0.0;
  o.transient = 2000.0;
  EXPECT_THROW(analysis::PoincareMap(*model, x0, s, o), models::ParameterError);
}

}  // namespace
}  // namespace sleigh
