// ModelInfo::control (model.h): what each catalogue entry says about its goals is what
// MakeController does with them, and the facts agree with the rest of the entry.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "sleigh/control/controller.h"
#include "sleigh/models/model.h"
#include "sleigh/models/viscous.h"

namespace sleigh {
namespace {

using models::SpeedPlan;

// The message of the ParameterError `make` throws, or "" when it does not throw.
template <class F>
std::string ErrorOf(F&& make) {
  try {
    make();
  } catch (const models::ParameterError& e) {
    return e.what();
  }
  return "";
}

// Default gains exactly on the bistable models, path goals only where harmonic balance plans.
TEST(ControlFacts, AgreeWithTheCatalogueEntry) {
  for (const auto& info : models::Catalogue()) {
    const auto model = models::MakeModel(info.id);
    EXPECT_EQ(models::ShapeWells(*model).has_value(), info.control.well_gains.has_value())
        << info.id;
    if (info.control.path_goals) {
      EXPECT_EQ(info.control.speed, SpeedPlan::kHarmonicBalance) << info.id;
    }
    // Harmonic balance is solved on the viscous sleigh's parameters: the model must have them.
    if (info.control.speed == SpeedPlan::kHarmonicBalance) {
      EXPECT_NO_THROW(models::ViscousSystem::Table().Apply(model->Params())) << info.id;
    }
  }
}

// A speed goal with a heading goes to harmonic balance where the entry says so; the shooting
// plan refuses the heading before it solves anything (so this costs no shooting).
TEST(ControlFacts, SpeedGoalsGoToThePlanTheEntryNames) {
  control::SpeedHeadingGoal goal;
  goal.speed = 0.2;
  goal.heading = 0.5;
  int harmonic = 0, shooting = 0;
  for (const auto& info : models::Catalogue()) {
    const auto model = models::MakeModel(info.id);
    if (!model->actuated()) continue;
    if (info.control.speed == SpeedPlan::kHarmonicBalance) {
      ++harmonic;
      EXPECT_EQ(control::MakeController(*model, goal)->Status().method, "harmonic_balance_ch4")
          << info.id;
    } else {
      ++shooting;
      EXPECT_EQ(
          ErrorOf([&] { control::MakeController(*model, goal); }),
          "parameter 'heading': heading control is available for the viscous sleigh only; give a "
          "speed alone for model '" +
              info.id + "'");
    }
  }
  // The loop saw the catalogue's actuated models: viscous; elastic_rotor, two_link, one_link,
  // compliant, kresling.
  EXPECT_EQ(harmonic, 1);
  EXPECT_EQ(shooting, 5);
}

// The messages name what the catalogue supports, in the same words as before the facts moved.
TEST(ControlFacts, RefusalsKeepTheirMessages) {
  const auto viscous = models::MakeModel("viscous");
  const auto compliant = models::MakeModel("compliant");
  EXPECT_EQ(
      ErrorOf([&] { control::MakeController(*viscous, control::WellGoal{}); }),
      "parameter 'goal': well goals need a bistable model (compliant, kresling); 'viscous' is not");
  control::PathGoal path;
  path.path = control::LinePath{};
  EXPECT_EQ(
      ErrorOf([&] { control::MakeController(*compliant, path); }),
      "parameter 'goal': path goals are available for the viscous sleigh only (vector pursuit on "
      "Chapter 4's harmonic balance); 'compliant' takes speed goals");
  EXPECT_EQ(ErrorOf([&] { control::MakeController(*viscous, path); }), "");
}

// A well goal without gains takes the entry's: tau = -K_p (s - s_d) - K_d s_dot, read off the
// torque at a shape 0.01 rad past the target at rest and at the target moving at 0.01 rad/s.
TEST(ControlFacts, WellGoalsTakeTheDefaultGains) {
  for (const std::string id : {"kresling", "compliant"}) {
    const auto model = models::MakeModel(id);
    const auto wells = models::ShapeWells(*model);
    ASSERT_TRUE(wells.has_value()) << id;
    const models::PdGains gains = *model->info().control.well_gains;
    control::WellGoal goal;
    goal.well = 1;
    const auto controller = control::MakeController(*model, goal);
    std::vector<double> x = model->DefaultInitialState();
    x[wells->shape_index] = wells->upper + 0.01;
    x[wells->rate_index] = 0.0;
    EXPECT_EQ(controller->Torque(0.0, x.data()), -gains.Kp * (x[wells->shape_index] - wells->upper))
        << id;
    x[wells->shape_index] = wells->upper;
    x[wells->rate_index] = 0.01;
    EXPECT_EQ(controller->Torque(0.0, x.data()), -gains.Kd * 0.01) << id;
  }
  // Fig. 8.12 on the Kresling sleigh; the compliant sleigh's own (goal.h).
  EXPECT_EQ(models::MakeModel("kresling")->info().control.well_gains->Kp, 400.0);
  EXPECT_EQ(models::MakeModel("kresling")->info().control.well_gains->Kd, 400.0);
  EXPECT_EQ(models::MakeModel("compliant")->info().control.well_gains->Kp, 2.0);
  EXPECT_EQ(models::MakeModel("compliant")->info().control.well_gains->Kd, 0.5);
}

}  // namespace
}  // namespace sleigh
