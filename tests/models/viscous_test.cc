// Viscous sleigh (3.1)-(3.2) under tau = 2 sin t (Fig. 3.1): a periodic orbit in (u, omega) with
// omega of zero mean, and a serpentine path with a constant mean heading.
#include <gtest/gtest.h>

#include <cmath>

#include "simulation.h"

namespace sleigh {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kOmega = 1.0, kA = 2.0;
constexpr double kPeriod = 2.0 * kPi / kOmega;
constexpr int kPerPeriod = 256;

double Torque(double t, const double*) { return kA * std::sin(kOmega * t); }

// Mean over one period of sample k..k+kPerPeriod by the trapezoid rule (exact for the
// harmonics a periodic orbit carries, up to aliasing far below the bounds used here).
double PeriodMean(const std::vector<testing::Sample>& s, size_t first, int index) {
  double sum = 0.0;
  for (int j = 0; j < kPerPeriod; ++j) sum += s[first + j].x[index];
  return sum / kPerPeriod;
}

class ViscousLimitCycle : public ::testing::Test {
 protected:
  void SetUp() override {
    model_ = models::MakeModel("viscous");  // Fig. 3.1 parameters
    // 60 periods: the slowest transient decays like exp(-c t / m) = exp(-0.5 t).
    traj_ = testing::Simulate(*model_, model_->DefaultInitialState(), 60 * kPeriod,
                              kPeriod / kPerPeriod, Torque, testing::Tight());
    ASSERT_EQ(traj_.size(), 60u * kPerPeriod + 1);
  }
  size_t PeriodStart(int period) const { return static_cast<size_t>(period) * kPerPeriod; }

  std::unique_ptr<models::Model> model_;
  std::vector<testing::Sample> traj_;
};

TEST_F(ViscousLimitCycle, VelocitiesSettleOnAPeriodicOrbit) {
  const size_t a = PeriodStart(58), b = PeriodStart(59);
  for (int j = 0; j < kPerPeriod; ++j) {
    EXPECT_NEAR(traj_[a + j].x[3], traj_[b + j].x[3], 1e-8);  // u
    EXPECT_NEAR(traj_[a + j].x[4], traj_[b + j].x[4], 1e-8);  // omega
  }
  // The orbit is not trivial: u has a positive mean, omega oscillates.
  EXPECT_GT(PeriodMean(traj_, b, 3), 0.1);
  double w_max = 0.0;
  for (int j = 0; j < kPerPeriod; ++j) w_max = std::max(w_max, std::abs(traj_[b + j].x[4]));
  EXPECT_GT(w_max, 0.3);
}

TEST_F(ViscousLimitCycle, OmegaHasZeroMean) {
  // The orbit has the symmetry omega(t + T/2) = -omega(t) of (3.1)-(3.2) under tau(t + T/2) =
  // -tau(t), so its mean vanishes; the bound is the integration error.
  EXPECT_NEAR(PeriodMean(traj_, PeriodStart(59), 4), 0.0, 1e-8);
}

TEST_F(ViscousLimitCycle, PathIsSerpentineWithConstantMeanHeading) {
  const double heading_58 = PeriodMean(traj_, PeriodStart(58), 2);
  const double heading_59 = PeriodMean(traj_, PeriodStart(59), 2);
  EXPECT_NEAR(heading_58, heading_59, 1e-8);
  // Net displacement per period: the same vector every period, along the mean heading.
  const auto& p0 = traj_[PeriodStart(58)].x;
  const auto& p1 = traj_[PeriodStart(59)].x;
  const auto& p2 = traj_[PeriodStart(60)].x;
  const double dx1 = p1[0] - p0[0], dy1 = p1[1] - p0[1];
  const double dx2 = p2[0] - p1[0], dy2 = p2[1] - p1[1];
  EXPECT_NEAR(dx1, dx2, 1e-7);
  EXPECT_NEAR(dy1, dy2, 1e-7);
  const double advance = std::hypot(dx1, dy1);
  EXPECT_GT(advance, 0.5);
  // Serpentine: the heading swings around its mean and the path leaves the mean line on both sides.
  const double ux = dx1 / advance, uy = dy1 / advance;
  double theta_min = 1e9, theta_max = -1e9, lateral_min = 1e9, lateral_max = -1e9;
  for (int j = 0; j < kPerPeriod; ++j) {
    const auto& x = traj_[PeriodStart(59) + j].x;
    theta_min = std::min(theta_min, x[2] - heading_59);
    theta_max = std::max(theta_max, x[2] - heading_59);
    const double lateral = -uy * (x[0] - p1[0]) + ux * (x[1] - p1[1]);
    lateral_min = std::min(lateral_min, lateral);
    lateral_max = std::max(lateral_max, lateral);
  }
  EXPECT_LT(theta_min, -0.1);
  EXPECT_GT(theta_max, 0.1);
  EXPECT_LT(lateral_min, -0.01);
  EXPECT_GT(lateral_max, 0.01);
}

}  // namespace
}  // namespace sleigh
