// Well switching (8.2.4): PD on the shape angle, then the periodic input again.
#include <gtest/gtest.h>

#include <cmath>

#include "sleigh/control/controller.h"
#include "sleigh/models/model.h"
#include "sleigh/sim/closed_loop.h"

namespace sleigh {
namespace {

struct SwitchRun {
  double switch_time = NAN, max_pd_torque = 0.0, final_shape = NAN;
  control::ControllerStatus status;
};

SwitchRun Switch(const std::string& id, const control::WellGoal& goal, double t_end) {
  const auto model = models::MakeModel(id);
  const auto wells = models::ShapeWells(*model);
  EXPECT_TRUE(wells.has_value());
  auto controller = control::MakeController(*model, goal, 0.0);
  SwitchRun run;
  const auto r = sim::RunClosedLoop(*model, *controller, model->DefaultInitialState(), 0.0, t_end,
                                    {}, [&](double t, const double* x, double tau) {
                                      const auto s = controller->Status();
                                      if (!s.converged)
                                        run.max_pd_torque =
                                            std::max(run.max_pd_torque, std::abs(tau));
                                      if (s.converged && std::isnan(run.switch_time))
                                        run.switch_time = t;
                                      run.final_shape = x[wells->shape_index];
                                    });
  EXPECT_TRUE(r.ok()) << r.reason;
  run.status = controller->Status();
  return run;
}

// Fig. 8.12: from the contracted well alpha_c to the extended alpha_e with K_p = K_d = 400, in
// under 5 s of simulated time. Measured: 2.67 s. The PD torque peaks at t = 0 at
// K_p |alpha_c - alpha_e| = 565 N m against the periodic input's A = 100: the same order of
// magnitude, as the text says (it shows no number).
TEST(WellSwitch, KreslingGoesFromContractedToExtendedWithinFiveSeconds) {
  control::WellGoal goal;
  goal.well = 0;          // alpha_e < alpha_c; gains: the Kresling default K_p = K_d = 400
  goal.tolerance = 0.07;  // 4 degrees: inside the extended well's basin
  goal.resume.A = 100.0;
  goal.resume.Omega = 1.0;
  const SwitchRun run = Switch("kresling", goal, 30.0);
  ASSERT_FALSE(std::isnan(run.switch_time)) << "never reached the target well";
  EXPECT_LT(run.switch_time, 5.0);
  EXPECT_LT(run.max_pd_torque, 10.0 * goal.resume.A);
  EXPECT_TRUE(run.status.converged);
  // After the switch the periodic input drives intrawell oscillations in the extended well.
  const auto wells = models::ShapeWells(*models::MakeModel("kresling"));
  EXPECT_LT(std::abs(run.final_shape - wells->lower), std::abs(run.final_shape - wells->upper));
}

// The compliant sleigh's torque acts on the body (the rotor at P), phi only through the coupling,
// so the PD on phi is slow and weakly damped; the text demonstrates the law on the Kresling
// sleigh, whose torque drives alpha directly. Measured: the switch completes at 17.7 s and the
// sleigh then stays in the open well under Fig. 8.4's input 1.5 cos(1.5 t).
TEST(WellSwitch, CompliantOpensFromTheClosedWell) {
  control::WellGoal goal;
  goal.well = 1;         // phi2, open; gains: the compliant default K_p = 2, K_d = 0.5
  goal.tolerance = 0.1;  // and |phi_dot| < 0.1 rad/s
  goal.resume.A = 1.5;
  goal.resume.Omega = 1.5;
  goal.resume.wave = control::Wave::kCos;
  const SwitchRun run = Switch("compliant", goal, 120.0);
  ASSERT_FALSE(std::isnan(run.switch_time));
  EXPECT_LT(run.switch_time, 40.0);
  EXPECT_LT(run.max_pd_torque, 5.0);
  const auto wells = models::ShapeWells(*models::MakeModel("compliant"));
  EXPECT_LT(std::abs(run.final_shape - wells->upper), std::abs(run.final_shape - wells->lower));
}

TEST(WellSwitch, NeedsABistableModel) {
  const auto viscous = models::MakeModel("viscous");
  control::WellGoal goal;
  EXPECT_THROW(control::MakeController(*viscous, goal), models::ParameterError);
  goal.well = 3;
  EXPECT_THROW(control::Validate(control::Goal{goal}), models::ParameterError);
}

}  // namespace
}  // namespace sleigh
