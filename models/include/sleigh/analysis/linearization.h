// Linearization of the reduced dynamics of a catalogue model, and what its eigenvalues say.
//
// Reduced state. Every catalogue model is invariant under planar motions (SE(2), the pose
// (x, y, theta) enters neither M, V, R nor the body-frame equations), so the shape and the
// reduced velocities z = x[3..nx) evolve on their own: z_dot = f_z(z; tau). Fixed points of f_z
// are the relative equilibria of the sleigh: rest, motion on a line (theta_dot = 0) or on a
// circle (theta_dot != 0) (Ch. 6, Table 6.1).
//
// Jacobian. D f_z is the lower-right block of Model::StateJacobian (forward AutoDiff through the
// generic engine; no finite differences).
//
// Energy levels. When the model conserves the energy E(z) (no dissipation, no torque), the fixed
// points are not isolated but come in families parametrized by E (the text's (6.5)). Then
// grad E^T D f_z = 0 at a fixed point (differentiate grad E . f_z = 0), so D f_z maps into the
// tangent space T = ker grad E^T of the level set, has one eigenvalue 0 along the family, and its
// remaining eigenvalues are those of the restriction to T, P^T (D f_z) P with P an orthonormal
// basis of T. That restriction is the linearization of the flow on the energy level, i.e. the
// text's D f_R of (6.6) in coordinates that do not single out u.
//
// Stability (Sec. 6.1): sigma = max Re(lambda); stable for sigma < -tolerance, unstable for
// sigma > tolerance, non-hyperbolic in between (linearization inconclusive).
#pragma once

#include <complex>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "sleigh/models/model.h"

namespace sleigh::analysis {

constexpr int kPoseSize = 3;  // x, y, theta lead every state vector

// z = x[3..nx) of a full state, and back (pose 0).
std::vector<double> ReducedState(const std::vector<double>& x);
std::vector<double> FullState(const std::vector<double>& z);

// f_z(z; tau) and D f_z (n x n, n = nx - 3) at the state x (pose ignored). False when the model
// is not defined there (non-finite values).
bool ReducedRates(const models::Model& model, const std::vector<double>& x, double tau,
                  Eigen::VectorXd* f);
bool ReducedJacobian(const models::Model& model, const std::vector<double>& x, double tau,
                     Eigen::MatrixXd* jacobian, Eigen::VectorXd* dfdtau = nullptr);
// grad_z E (n) and E.
double ReducedEnergyGradient(const models::Model& model, const std::vector<double>& x,
                             Eigen::VectorXd* gradient);

// P^T J P with P an orthonormal basis of the complement of `normal` (see the header comment).
Eigen::MatrixXd RestrictToLevel(const Eigen::MatrixXd& jacobian, const Eigen::VectorXd& normal);
// The Jacobian of the flow on the level in the chart that eliminates coordinate k through the
// energy (the text's D f_R of (6.6) eliminates u): with y the other coordinates and
// dz_k/dy = -grad_y E / dE/dz_k,  J_R = J_yy + J_yk (dz_k/dy)^T. At a fixed point it is similar
// to RestrictToLevel's; off fixed points (where the text's chart is all there is) it is the
// derivative of the chart's vector field, not a linearization about anything.
Eigen::MatrixXd EliminateAlongLevel(const Eigen::MatrixXd& jacobian,
                                    const Eigen::VectorXd& gradient, int k);

struct Spectrum {
  std::vector<std::complex<double>> eigenvalues;  // sorted by descending real part
  double sigma = 0.0;                             // max real part
  int unstable = 0;                               // eigenvalues with Re > tolerance
  int neutral = 0;                                // |Re| <= tolerance
  int complex_pairs = 0;
  std::string stability;  // "stable" | "unstable" | "non-hyperbolic"
  std::string type;       // "stable node", "stable focus", "unstable node", "unstable focus",
                          // "saddle (k unstable)", "centre", "non-hyperbolic"
};
// Eigenvalues (Eigen's EigenSolver) and their classification. An eigenvalue counts as complex
// when |Im| > tolerance; tolerance also bounds |Re| of a neutral one.
Spectrum Classify(const Eigen::MatrixXd& jacobian, double tolerance = 1e-9);

// The motion a fixed point of f_z stands for, from the pose rates at theta = 0.
struct Motion {
  std::string kind;        // "rest" | "line" | "circle"
  double speed = 0.0;      // [m/s] |(x_dot, y_dot)| of the model's reference point (x, y)
  double turn_rate = 0.0;  // [rad/s] theta_dot
  double radius = 0.0;     // [m] speed / |turn_rate| for a circle (0 otherwise)
};
Motion ClassifyMotion(const models::Model& model, const std::vector<double>& x, double tau,
                      double tolerance = 1e-9);

}  // namespace sleigh::analysis
