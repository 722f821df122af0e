// Bad parameters and states are rejected with messages that name them, never a crash.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "sleigh/models/model.h"
#include "sleigh/sim/integrator.h"

namespace sleigh {
namespace {

using models::ParameterError;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Expects `f` to throw ParameterError naming `name`.
template <class F>
void ExpectRejected(F f, const std::string& name) {
  try {
    f();
    ADD_FAILURE() << "expected ParameterError for '" << name << "'";
  } catch (const ParameterError& e) {
    EXPECT_EQ(e.name(), name) << e.what();
    EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
  }
}

TEST(Validation, RejectsBadParametersByName) {
  ExpectRejected([] { models::MakeModel("viscous", {{"m", -1.0}}); }, "m");
  ExpectRejected([] { models::MakeModel("viscous", {{"m", 0.0}}); }, "m");
  ExpectRejected([] { models::MakeModel("viscous", {{"I", -0.1}}); }, "I");
  ExpectRejected([] { models::MakeModel("viscous", {{"c", kNaN}}); }, "c");
  ExpectRejected([] { models::MakeModel("viscous", {{"b", INFINITY}}); }, "b");
  ExpectRejected([] { models::MakeModel("chaplygin", {{"J", -2.0}}); }, "J");
  ExpectRejected([] { models::MakeModel("chaplygin", {{"mass", 1.0}}); }, "mass");
}

TEST(Validation, RejectsUnknownModel) {
  ExpectRejected([] { models::MakeModel("hovercraft"); }, "model");
}

TEST(Validation, RejectsBadInitialState) {
  const auto model = models::MakeModel("viscous");
  ExpectRejected([&] { models::InitialState(*model, {{"omega2", 1.0}}); }, "omega2");
  ExpectRejected([&] { models::InitialState(*model, {{"u", kNaN}}); }, "u");
  EXPECT_EQ(models::InitialState(*model, {{"u", 0.5}})[3], 0.5);
}

TEST(Validation, IntegratorRejectsNonFiniteStateAndBadTolerances) {
  const auto model = models::MakeModel("viscous");
  sim::Integrator integrator(*model);
  const double bad[5] = {0, 0, 0, kNaN, 0};
  ExpectRejected([&] { integrator.Reset(0.0, bad); }, "u");
  sim::IntegratorOptions options;
  options.rtol = -1.0;
  ExpectRejected([&] { sim::Integrator i(*model, options); }, "rtol");
}

}  // namespace
}  // namespace sleigh
