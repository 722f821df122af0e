// The runner's constraint and kinematic map shared by the models (planar_body.h), checked
// against the geometry they come from, and W S = 0 on every model of the catalogue.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "sleigh/models/model.h"
#include "sleigh/models/planar_body.h"

namespace sleigh {
namespace {

using models::Mat;
using models::Vec;

// Seeded random q in [-3, 3]^4, v in [-2, 2]^3, a in [0, 2].
struct Sample {
  Vec<double, 4> q;
  Vec<double, 3> v;
  double a;
};
std::vector<Sample> Samples() {
  std::mt19937 rng(20261218);
  std::uniform_real_distribution<double> coordinate(-3.0, 3.0), velocity(-2.0, 2.0), arm(0.0, 2.0);
  std::vector<Sample> out(100);
  for (auto& s : out) {
    for (int i = 0; i < 4; ++i) s.q(i) = coordinate(rng);
    for (int i = 0; i < 3; ++i) s.v(i) = velocity(rng);
    s.a = arm(rng);
  }
  return out;
}

// The contact point P = (x, y) - a X_b differentiated with AutoDiff: its lateral velocity row is
// W, and the velocity S v makes it move along X_b at u = v(0). A sign slip of a in W or in S
// fails here even when W S = 0 still holds.
TEST(PlanarBody, WheelConstraintAndMapFollowFromTheContactPoint) {
  using Gradient = Vec<double, 4>;
  using AD = Eigen::AutoDiffScalar<Gradient>;
  for (const Sample& s : Samples()) {
    Vec<AD, 4> q;
    for (int i = 0; i < 4; ++i) q(i) = AD(s.q(i), Gradient::Unit(i));
    const AD px = q(0) - s.a * cos(q(2)), py = q(1) - s.a * sin(q(2));
    Mat<double, 2, 4> J;  // P_dot = J q_dot
    J.row(0) = px.derivatives().transpose();
    J.row(1) = py.derivatives().transpose();
    const double th = s.q(2);
    const Vec<double, 2> X(std::cos(th), std::sin(th)), Y(-std::sin(th), std::cos(th));
    const Mat<double, 1, 4> W = models::WheelConstraint(s.q, s.a);
    const Mat<double, 1, 4> lateral = Y.transpose() * J;
    for (int k = 0; k < 4; ++k) EXPECT_NEAR(W(0, k), lateral(0, k), 1e-15) << k;

    Mat<double, 4, 3> S = models::WheelKinematicMap(s.q, s.a);
    S(3, 2) = 1.0;  // a shape rate, as the models fill it
    const Vec<double, 4> q_dot = S * s.v;
    const Vec<double, 2> p_dot = J * q_dot;
    EXPECT_NEAR(Y.dot(p_dot), 0.0, 1e-14);
    EXPECT_NEAR(X.dot(p_dot), s.v(0), 1e-14);
    EXPECT_EQ(q_dot(2), s.v(1));  // theta_dot = omega
    EXPECT_NEAR(models::ForwardSpeed(s.q, q_dot), s.v(0), 1e-14);
    // The AutoDiff scalar goes through the helpers too (the engine differentiates S and R).
    const Mat<AD, 4, 3> S_ad = models::WheelKinematicMap(q, s.a);
    EXPECT_NEAR(S_ad(0, 0).derivatives()(2), -std::sin(th), 1e-15);
    EXPECT_NEAR(S_ad(1, 1).derivatives()(2), -s.a * std::sin(th), 1e-15);
  }
}

// W(q) q_dot = 0 for the q_dot every model produces, on both evaluation paths.
TEST(PlanarBody, EveryModelMovesWithinItsConstraint) {
  std::mt19937 rng(20261219);
  std::uniform_real_distribution<double> coordinate(-3.0, 3.0), velocity(-2.0, 2.0);
  for (const auto& info : models::Catalogue()) {
    for (const auto path : {models::EvalPath::kClosedForm, models::EvalPath::kEngine}) {
      const auto model = models::MakeModel(info.id, {}, path);
      std::vector<double> x(model->nx());
      for (int trial = 0; trial < 50; ++trial) {
        for (int i = 0; i < model->nx(); ++i)
          x[i] = i < model->nq() ? coordinate(rng) : velocity(rng);
        // Terms of size |v| (1 + a) <= ~30 (kresling's a = 10) cancel: round-off of 1e-13.
        EXPECT_NEAR(model->ConstraintVelocity(x.data()), 0.0, 1e-13)
            << info.id << " " << ToString(path);
      }
    }
  }
}

}  // namespace
}  // namespace sleigh
