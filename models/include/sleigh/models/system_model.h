// Turns a System (see engine.h for the concept) into a runtime Model.
//
// A System additionally supplies:
//   Params, Table(), Validate(p)        parameters, their field table, validation (throws)
//   Info()                              static ModelInfo (coordinates, units, reference)
//   DefaultInitialState(p)              the dissertation's figure initial condition, size nq + nv
//   kHasClosedForm and, if true,
//   ClosedForm(p, q, v, tau, &v_dot, &lambda)   the printed reduced equations (fast path)
#pragma once

#include <cmath>

#include "sleigh/models/closed_form_jacobian.h"
#include "sleigh/models/engine.h"
#include "sleigh/models/model.h"

namespace sleigh::models {

template <class System>
class SystemModel final : public Model {
 public:
  static constexpr int kNq = System::kNq;
  static constexpr int kNv = System::kNv;
  using SystemParams = typename System::Params;

  SystemModel(const SystemParams& params, EvalPath path) : params_(params), path_(path) {
    System::Validate(params_);
    if (path_ == EvalPath::kClosedForm && !System::kHasClosedForm)
      throw ParameterError("path", "model '" + System::Info().id + "' has no closed form");
  }

  const ModelInfo& info() const override { return System::Info(); }
  EvalPath path() const override { return path_; }
  ParamMap Params() const override { return System::Table().ToMap(params_); }
  const SystemParams& params() const { return params_; }

  bool Derivatives(const double* x, double tau, double* xdot, double* lambda) const override {
    const Eigen::Map<const Vec<double, kNq>> q(x);
    const Eigen::Map<const Vec<double, kNv>> v(x + kNq);
    Eigen::Map<Vec<double, kNq>> q_dot(xdot);
    Eigen::Map<Vec<double, kNv>> v_dot(xdot + kNq);
    double lam = 0.0;
    if (path_ == EvalPath::kClosedForm) {
      if constexpr (System::kHasClosedForm) {
        Vec<double, kNv> vd;
        System::ClosedForm(params_, q, v, tau, &vd, &lam);
        v_dot = vd;
        q_dot = System::template KinematicMap<double>(params_, q) * v;
      }
    } else {
      typename Engine<System>::Output out;
      Engine<System>::Evaluate(params_, q, v, tau, &out);
      q_dot = out.q_dot;
      v_dot = out.v_dot;
      lam = out.lambda(0);
    }
    if (lambda != nullptr) *lambda = lam;
    bool finite = std::isfinite(lam);
    for (int i = 0; i < kNq + kNv; ++i) finite = finite && std::isfinite(xdot[i]);
    return finite;
  }

  double KineticEnergy(const double* x) const override {
    const Eigen::Map<const Vec<double, kNq>> q(x);
    const Eigen::Map<const Vec<double, kNv>> v(x + kNq);
    const Vec<double, kNq> q_dot = System::template KinematicMap<double>(params_, q) * v;
    return 0.5 * q_dot.dot(System::template MassMatrix<double>(params_, q) * q_dot);
  }

  double PotentialEnergy(const double* x) const override {
    const Eigen::Map<const Vec<double, kNq>> q(x);
    return System::template Potential<double>(params_, Vec<double, kNq>(q));
  }

  double ConstraintVelocity(const double* x) const override {
    double xdot[kNq + kNv];
    Derivatives(x, 0.0, xdot, nullptr);
    const Eigen::Map<const Vec<double, kNq>> q(x);
    const Eigen::Map<const Vec<double, kNq>> q_dot(xdot);
    return (System::template Constraint<double>(params_, Vec<double, kNq>(q)) * q_dot)(0);
  }

  double InputPower(const double* x, double tau) const override {
    const Eigen::Map<const Vec<double, kNq>> q(x);
    const Eigen::Map<const Vec<double, kNv>> v(x + kNq);
    const Vec<double, kNq> q_dot = System::template KinematicMap<double>(params_, q) * v;
    return tau * System::InputMap(params_, Vec<double, kNq>(q)).dot(q_dot);
  }

  // The closed form's own Jacobian where the System templates its reduced equations and that
  // path is chosen (closed_form_jacobian.h), the engine's otherwise.
  bool StateJacobian(const double* x, double tau, double* dfdx, double* dfdtau) const override {
    using E = Engine<System>;
    typename E::JacobianMatrix J;
    Vec<double, kNq + kNv> J_tau;
    const Vec<double, kNq> q = Eigen::Map<const Vec<double, kNq>>(x);
    const Vec<double, kNv> v = Eigen::Map<const Vec<double, kNv>>(x + kNq);
    bool closed = false;
    if constexpr (HasReducedTerms<System>::value) {
      closed = path_ == EvalPath::kClosedForm;
      if (closed) ClosedFormJacobian<System>(params_, q, v, tau, &J, &J_tau);
    }
    if (!closed) E::Jacobian(params_, q, v, tau, &J, &J_tau);
    Eigen::Map<typename E::JacobianMatrix> dfdx_out(dfdx);
    dfdx_out = J;
    if (dfdtau != nullptr) {
      Eigen::Map<Vec<double, kNq + kNv>> dfdtau_out(dfdtau);
      dfdtau_out = J_tau;
    }
    return J.allFinite() && J_tau.allFinite();
  }

  double EnergyGradient(const double* x, double* gradient) const override {
    Vec<double, kNq + kNv> g;
    const double E = Engine<System>::EnergyGradient(
        params_, Vec<double, kNq>(Eigen::Map<const Vec<double, kNq>>(x)),
        Vec<double, kNv>(Eigen::Map<const Vec<double, kNv>>(x + kNq)), &g);
    Eigen::Map<Vec<double, kNq + kNv>> gradient_out(gradient);
    gradient_out = g;
    return E;
  }

  std::vector<double> DefaultInitialState() const override {
    const Vec<double, kNq + kNv> x0 = System::DefaultInitialState(params_);
    return std::vector<double>(x0.data(), x0.data() + kNq + kNv);
  }

 private:
  SystemParams params_;
  EvalPath path_;
};

// Builds the ModelInfo of a System from its field table and coordinate lists.
template <class System>
ModelInfo MakeInfo(std::string id, std::string summary, std::string reference,
                   std::vector<Coordinate> q, std::vector<Coordinate> v, std::string input,
                   ControlFacts control = {}) {
  ModelInfo info;
  info.id = std::move(id);
  info.summary = std::move(summary);
  info.reference = std::move(reference);
  info.params = System::Table().Specs();
  info.q = std::move(q);
  info.v = std::move(v);
  info.input = std::move(input);
  info.has_closed_form = System::kHasClosedForm;
  info.control = control;
  return info;
}

// The pose coordinates every model starts with.
inline std::vector<Coordinate> PoseCoordinates(const std::string& point) {
  return {{"x", "m", false, "x of " + point + " in the world frame"},
          {"y", "m", false, "y of " + point + " in the world frame"},
          {"theta", "rad", true, "heading of the body axis X_b"}};
}

}  // namespace sleigh::models
