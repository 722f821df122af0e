#include "sleigh/analysis/continuation.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <memory>

#include "sleigh/sim/newton.h"

namespace sleigh::analysis {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

double Sign(double v) { return v > 0.0 ? 1.0 : (v < 0.0 ? -1.0 : 0.0); }

// G(y; p) of the header for one setup, with its derivatives.
class Family {
 public:
  Family(const ContinuationSetup& setup, double p0) : setup_(setup) {
    kind_ = setup.parameter == "E"     ? Kind::kEnergy
            : setup.parameter == "tau" ? Kind::kTorque
                                       : Kind::kModelParameter;
    on_level_ = kind_ == Kind::kEnergy || setup.problem.energy.has_value();
    if (kind_ == Kind::kModelParameter) {
      bool known = false;
      const models::ModelInfo* info = nullptr;
      for (const auto& i : models::Catalogue())
        if (i.id == setup.model_id) info = &i;
      if (info == nullptr) {
        models::MakeModel(setup.model_id);  // throws the catalogue's error
        throw models::ParameterError("model", "unknown model '" + setup.model_id + "'");
      }
      for (const auto& s : info->params) known = known || s.name == setup.parameter;
      for (const auto& s : info->scaled_params) known = known || s.name == setup.parameter;
      if (!known)
        throw models::ParameterError(setup.parameter,
                                     "not a parameter of '" + setup.model_id + "' (nor E or tau)");
    }
    if (on_level_ && (kind_ == Kind::kTorque || setup.problem.tau != 0.0))
      throw models::ParameterError("tau", "an energy level needs tau = 0 (a torque does work)");
    n_ = Model(p0).nx() - kPoseSize;
    if (kind_ == Kind::kTorque && !Model(p0).actuated())
      throw models::ParameterError("parameter", "model '" + setup.model_id + "' has no actuator");
  }

  int n() const { return n_; }
  int m() const { return on_level_ ? n_ + 1 : n_; }

  const models::Model& Model(double p) {
    const double key = kind_ == Kind::kModelParameter ? p : 0.0;
    auto it = models_.find(key);
    if (it != models_.end()) return *it->second;
    if (models_.size() > 8) models_.clear();
    models::ParamMap params = setup_.params;
    if (kind_ == Kind::kModelParameter) params[setup_.parameter] = p;
    auto model = models::MakeModel(setup_.model_id, params, setup_.path);
    return *models_.emplace(key, std::move(model)).first->second;
  }

  EquilibriumProblem Problem(double p) const {
    EquilibriumProblem problem = setup_.problem;
    if (kind_ == Kind::kEnergy) problem.energy = p;
    if (kind_ == Kind::kTorque) problem.tau = p;
    return problem;
  }

  // The unfolding direction for the next corrector: grad E at the last accepted point.
  void SetUnfolding(const VectorXd& y, double p) {
    if (!on_level_) return;
    VectorXd grad;
    ReducedEnergyGradient(Model(p), FullState(Head(y)), &grad);
    if (grad.norm() > 0.0 && grad.allFinite()) w_ = grad.normalized();
  }

  // G(y; p), and when asked G_y (m x m) and G_p (m).
  bool Evaluate(const VectorXd& y, double p, VectorXd* G, MatrixXd* Gy, VectorXd* Gp) {
    if (!EvaluateAt(y, p, G, Gy, kind_ == Kind::kTorque ? Gp : nullptr)) return false;
    if (Gp == nullptr) return true;
    if (kind_ == Kind::kEnergy) {
      *Gp = VectorXd::Zero(m());
      (*Gp)(n_) = -1.0 / Scale(p);
    } else if (kind_ == Kind::kModelParameter) {
      const double h = 1e-6 * std::max(1.0, std::abs(p));
      VectorXd Ga, Gb;
      if (!EvaluateAt(y, p + h, &Ga, nullptr, nullptr) ||
          !EvaluateAt(y, p - h, &Gb, nullptr, nullptr))
        return false;
      *Gp = (Ga - Gb) / (2.0 * h);
    }
    return true;
  }

  // The fixed point y at p as an Equilibrium with its spectrum.
  Equilibrium Point(const VectorXd& y, double p, const EquilibriumOptions& options) {
    Equilibrium eq;
    eq.converged = true;
    eq.x = FullState(Head(y));
    eq.unfolding = on_level_ ? y(n_) : 0.0;
    VectorXd G;
    Evaluate(y, p, &G, nullptr, nullptr);
    eq.residual = G.lpNorm<Eigen::Infinity>();
    Characterize(Model(p), Problem(p), options, &eq);
    return eq;
  }

 private:
  enum class Kind { kEnergy, kTorque, kModelParameter };

  std::vector<double> Head(const VectorXd& y) const {
    return std::vector<double>(y.data(), y.data() + n_);
  }
  double Scale(double p) const {
    const double E0 = kind_ == Kind::kEnergy ? p : setup_.problem.energy.value_or(1.0);
    return std::max(1.0, std::abs(E0));
  }

  bool EvaluateAt(const VectorXd& y, double p, VectorXd* G, MatrixXd* Gy, VectorXd* G_tau) {
    const models::Model& model = Model(p);
    const EquilibriumProblem problem = Problem(p);
    const std::vector<double> x = FullState(Head(y));
    VectorXd f;
    if (!ReducedRates(model, x, problem.tau, &f)) return false;
    G->resize(m());
    if (w_.size() != n_) w_ = VectorXd::Unit(n_, 0);
    const double s = on_level_ ? y(n_) : 0.0;
    G->head(n_) = f + s * w_;
    VectorXd grad;
    if (on_level_) (*G)(n_) = (ReducedEnergyGradient(model, x, &grad) - *problem.energy) / Scale(p);
    if (Gy != nullptr || G_tau != nullptr) {
      MatrixXd J;
      VectorXd J_tau;
      if (!ReducedJacobian(model, x, problem.tau, &J, &J_tau)) return false;
      if (Gy != nullptr) {
        *Gy = MatrixXd::Zero(m(), m());
        Gy->topLeftCorner(n_, n_) = J;
        if (on_level_) {
          Gy->block(0, n_, n_, 1) = w_;
          Gy->block(n_, 0, 1, n_) = grad.transpose() / Scale(p);
        }
      }
      if (G_tau != nullptr) *G_tau = J_tau;
    }
    return G->allFinite();
  }

  const ContinuationSetup& setup_;
  Kind kind_;
  bool on_level_ = false;
  int n_ = 0;
  VectorXd w_;
  std::map<double, std::unique_ptr<models::Model>> models_;
};

struct Node {
  VectorXd y;
  double p = 0.0;
  VectorXd t;  // unit tangent in (y, p) (pseudo-arclength only)
  Equilibrium eq;
};

class Continuer {
 public:
  Continuer(const ContinuationSetup& setup, const ContinuationOptions& options)
      : family_(setup, options.start), options_(options) {}

  // Newton at fixed p from y (in place).
  bool Natural(double p, VectorXd* y) {
    const int m = family_.m();
    sim::ResidualFn residual = [&](const double* yy, double* G, double* jac) {
      VectorXd Gv;
      MatrixXd Gy;
      if (!family_.Evaluate(Eigen::Map<const VectorXd>(yy, m), p, &Gv, jac ? &Gy : nullptr,
                            nullptr))
        return false;
      Eigen::Map<VectorXd>(G, m) = Gv;
      if (jac != nullptr) Eigen::Map<MatrixXd>(jac, m, m) = Gy;
      return true;
    };
    std::vector<double> z(y->data(), y->data() + m);
    if (!Solve(residual, &z)) return false;
    *y = Eigen::Map<VectorXd>(z.data(), m);
    return true;
  }

  // Newton on G = 0, t . (Y - pred) = 0 from pred (pseudo-arclength corrector).
  bool Arclength(const VectorXd& pred, const VectorXd& t, VectorXd* Y) {
    const int m = family_.m();
    sim::ResidualFn residual = [&](const double* YY, double* H, double* jac) {
      const Eigen::Map<const VectorXd> Yv(YY, m + 1);
      VectorXd G, Gp;
      MatrixXd Gy;
      if (!family_.Evaluate(Yv.head(m), Yv(m), &G, jac ? &Gy : nullptr, jac ? &Gp : nullptr))
        return false;
      Eigen::Map<VectorXd> Hv(H, m + 1);
      Hv.head(m) = G;
      Hv(m) = t.dot(Yv - pred);
      if (jac != nullptr) {
        Eigen::Map<MatrixXd> Jm(jac, m + 1, m + 1);
        Jm.topLeftCorner(m, m) = Gy;
        Jm.block(0, m, m, 1) = Gp;
        Jm.row(m) = t.transpose();
      }
      return true;
    };
    std::vector<double> z(pred.data(), pred.data() + m + 1);
    if (!Solve(residual, &z)) return false;
    *Y = Eigen::Map<VectorXd>(z.data(), m + 1);
    return true;
  }

  // Unit tangent at (y, p): [G_y G_p; previous^T] t = e_{m+1}.
  bool Tangent(const VectorXd& y, double p, const VectorXd& previous, VectorXd* t) {
    const int m = family_.m();
    VectorXd G, Gp;
    MatrixXd Gy;
    if (!family_.Evaluate(y, p, &G, &Gy, &Gp)) return false;
    MatrixXd A(m + 1, m + 1);
    A.topLeftCorner(m, m) = Gy;
    A.block(0, m, m, 1) = Gp;
    A.row(m) = previous.transpose();
    *t = A.fullPivLu().solve(VectorXd::Unit(m + 1, m));
    if (!t->allFinite() || t->norm() == 0.0) return false;
    t->normalize();
    return true;
  }

  Node MakeNode(const VectorXd& y, double p, const VectorXd& t) {
    Node node{y, p, t, family_.Point(y, p, options_.equilibrium)};
    family_.SetUnfolding(y, p);
    return node;
  }

  Branch Run(const std::vector<double>& seed);

 private:
  // The residual tolerance scales with the square of the largest state entry: f_z is quadratic
  // in the velocities, so its round-off grows like |z|^2 (an absolute 1e-11 is out of reach for
  // omega1 ~ 50).
  bool Solve(const sim::ResidualFn& residual, std::vector<double>* z) {
    double scale = 1.0;
    for (int i = 0; i < family_.n(); ++i) scale = std::max(scale, std::abs((*z)[i]));
    sim::NewtonOptions newton;
    newton.residual_tolerance = options_.equilibrium.residual_tolerance * scale * scale;
    newton.max_iterations = 25;
    const sim::NewtonResult r = sim::SolveNewton(residual, z, true, newton);
    last_iterations_ = r.iterations;
    return r.converged;
  }

  void Detect(const Node& a, const Node& b, Branch* branch);
  void LocateInParameter(const std::string& kind, const Node& a, const Node& b,
                         const std::function<bool(const Spectrum&)>& like_a, Branch* branch);
  void LocateFold(const Node& a, const Node& b, Branch* branch);

  Family family_;
  const ContinuationOptions& options_;
  int last_iterations_ = 0;
};

// Max real part over the complex pairs, NaN without one.
double PairRealPart(const Spectrum& s, double tol) {
  double best = std::numeric_limits<double>::quiet_NaN();
  for (const auto& l : s.eigenvalues)
    if (std::abs(l.imag()) > tol && !(l.real() <= best)) best = l.real();
  return best;
}
// Sign of the product of the eigenvalues (the determinant).
double DeterminantSign(const Spectrum& s) {
  std::complex<double> product = 1.0;
  for (const auto& l : s.eigenvalues) product *= l;
  return Sign(product.real());
}

void Continuer::LocateInParameter(const std::string& kind, const Node& a, const Node& b,
                                  const std::function<bool(const Spectrum&)>& like_a,
                                  Branch* branch) {
  double lo = a.p, hi = b.p;
  VectorXd y_lo = a.y, y_hi = b.y;
  Equilibrium at = a.eq;
  while (std::abs(hi - lo) > options_.locate_tolerance) {
    const double mid = 0.5 * (lo + hi);
    VectorXd y = 0.5 * (y_lo + y_hi);
    if (!Natural(mid, &y) && !Natural(mid, &(y = y_lo)) && !Natural(mid, &(y = y_hi))) break;
    const Equilibrium eq = family_.Point(y, mid, options_.equilibrium);
    if (like_a(eq.spectrum))
      lo = mid, y_lo = y;
    else
      hi = mid, y_hi = y;
    at = eq;
  }
  BranchEvent e;
  e.kind = kind;
  e.p = 0.5 * (lo + hi);
  e.bracket = std::abs(hi - lo);
  VectorXd y = 0.5 * (y_lo + y_hi);
  e.eq = Natural(e.p, &y) ? family_.Point(y, e.p, options_.equilibrium) : at;
  if (kind == "hopf") {
    // the pair nearest the imaginary axis
    double best = INFINITY;
    for (const auto& l : e.eq.spectrum.eigenvalues)
      if (std::abs(l.imag()) > options_.equilibrium.eigen_tolerance && std::abs(l.real()) < best)
        best = std::abs(l.real()), e.frequency = std::abs(l.imag());
  }
  branch->events.push_back(e);
}

void Continuer::LocateFold(const Node& a, const Node& b, Branch* branch) {
  const int m = family_.m();
  const double direction = Sign(a.t(m));
  // b solved the corrector on the hyperplane t_a . (Y - Y_a) = sigma_b: bisect sigma in [0,
  // sigma_b].
  VectorXd Ya(m + 1), Yb(m + 1);
  Ya << a.y, a.p;
  Yb << b.y, b.p;
  double lo = 0.0, hi = a.t.dot(Yb - Ya);
  VectorXd Y_mid(m + 1);
  Y_mid << a.y, a.p;
  double p_lo = a.p, p_hi = a.p;
  while (hi - lo > options_.locate_tolerance) {
    const double mid = 0.5 * (lo + hi);
    VectorXd pred(m + 1), Y;
    pred << a.y, a.p;
    pred += mid * a.t;
    VectorXd t;
    if (!Arclength(pred, a.t, &Y) || !Tangent(Y.head(m), Y(m), a.t, &t)) break;
    Y_mid = Y;
    if (Sign(t(m)) == direction)
      lo = mid, p_lo = Y(m);
    else
      hi = mid, p_hi = Y(m);
  }
  BranchEvent e;
  e.kind = "fold";
  e.p = Y_mid(m);
  e.bracket = std::max(std::abs(p_hi - e.p), std::abs(p_lo - e.p));
  e.eq = family_.Point(Y_mid.head(m), e.p, options_.equilibrium);
  branch->events.push_back(e);
}

void Continuer::Detect(const Node& a, const Node& b, Branch* branch) {
  const double tol = options_.equilibrium.eigen_tolerance;
  const Spectrum& sa = a.eq.spectrum;
  const Spectrum& sb = b.eq.spectrum;
  const int m = family_.m();
  const bool turned = options_.arclength && Sign(a.t(m)) != Sign(b.t(m));
  if (turned) {
    LocateFold(a, b, branch);
    return;  // bisection in p is ill-posed across a fold
  }
  if (DeterminantSign(sa) != DeterminantSign(sb)) {
    const double sign_a = DeterminantSign(sa);
    LocateInParameter(
        "branch_point", a, b, [sign_a](const Spectrum& s) { return DeterminantSign(s) == sign_a; },
        branch);
  }
  const double ha = PairRealPart(sa, tol), hb = PairRealPart(sb, tol);
  if (std::isfinite(ha) && std::isfinite(hb) && Sign(ha) != Sign(hb)) {
    const double sign_a = Sign(ha);
    LocateInParameter(
        "hopf", a, b,
        [sign_a, tol](const Spectrum& s) { return Sign(PairRealPart(s, tol)) == sign_a; }, branch);
  }
  if (sa.complex_pairs != sb.complex_pairs) {
    const int pairs_a = sa.complex_pairs;
    LocateInParameter(
        "node_focus", a, b, [pairs_a](const Spectrum& s) { return s.complex_pairs == pairs_a; },
        branch);
  }
}

Branch Continuer::Run(const std::vector<double>& seed) {
  Branch branch;
  const int m = family_.m();
  const double lo = std::min(options_.start, options_.end),
               hi = std::max(options_.start, options_.end);
  const double direction = Sign(options_.end - options_.start);
  auto inside = [&](double p) {
    return p >= lo - 1e-12 * std::max(1.0, std::abs(lo)) &&
           p <= hi + 1e-12 * std::max(1.0, std::abs(hi));
  };

  // The seed at p = start, by the equilibrium solver (its unfolding, its messages).
  const Equilibrium first =
      SolveEquilibrium(family_.Model(options_.start), FullState(ReducedState(seed)),
                       family_.Problem(options_.start), options_.equilibrium);
  if (!first.converged) {
    branch.message = "no equilibrium at the start: " + first.message;
    return branch;
  }
  VectorXd y(m);
  for (int i = 0; i < family_.n(); ++i) y(i) = first.x[kPoseSize + i];
  if (m > family_.n()) y(family_.n()) = 0.0;
  family_.SetUnfolding(y, options_.start);
  if (!Natural(options_.start, &y)) {
    branch.message = "no equilibrium at the start of the range";
    return branch;
  }
  VectorXd t = VectorXd::Unit(m + 1, m) * direction;
  if (options_.arclength && !Tangent(y, options_.start, t, &t)) {
    branch.message = "no tangent at the start (a singular point)";
    return branch;
  }
  if (options_.arclength && Sign(t(m)) != direction && t(m) != 0.0) t = -t;
  Node node = MakeNode(y, options_.start, t);
  branch.points.push_back({node.p, node.eq});

  double ds = options_.step, dp_previous = 0.0;
  VectorXd y_previous = y;
  while (static_cast<int>(branch.points.size()) < options_.max_points) {
    Node next;
    bool ok = false;
    if (options_.arclength) {
      VectorXd pred(m + 1), Y, t_new;
      pred << node.y, node.p;
      pred += ds * node.t;
      ok = Arclength(pred, node.t, &Y) && Tangent(Y.head(m), Y(m), node.t, &t_new) &&
           t_new.dot(node.t) > 0.5;  // a sharp turn: the step jumped branches
      if (ok) next = Node{Y.head(m), Y(m), t_new, {}};
    } else {
      const double p = node.p + direction * ds;
      VectorXd yy = node.y;
      if (dp_previous != 0.0) yy += (node.y - y_previous) * (direction * ds / dp_previous);
      ok = Natural(p, &yy);
      if (ok) next = Node{yy, p, VectorXd(), {}};
    }
    if (!ok) {
      ds *= 0.5;
      if (ds < options_.min_step) {
        branch.message = options_.arclength
                             ? "the step fell below min_step at p = " + models::FormatValue(node.p)
                             : "no solution beyond p = " + models::FormatValue(node.p) +
                                   " (a fold? use pseudo-arclength)";
        return branch;
      }
      continue;
    }
    bool last = false;
    if (!inside(next.p)) {
      // solve on the boundary the branch crossed, from the interpolated state
      const double boundary = next.p > hi ? hi : lo;
      const double f = (boundary - node.p) / (next.p - node.p);
      VectorXd yy = node.y + f * (next.y - node.y);
      if (!Natural(boundary, &yy)) {
        branch.message = "no solution on the boundary p = " + models::FormatValue(boundary);
        return branch;
      }
      next.y = yy;
      next.t = options_.arclength ? VectorXd(node.t) : VectorXd();
      if (options_.arclength) Tangent(yy, boundary, node.t, &next.t);
      next.p = boundary;
      last = true;
    }
    const int iterations = last_iterations_;
    Node done = MakeNode(next.y, next.p, next.t);
    Detect(node, done, &branch);
    branch.points.push_back({done.p, done.eq});
    dp_previous = done.p - node.p;
    y_previous = node.y;
    node = done;
    if (last) {
      branch.completed = true;
      return branch;
    }
    if (iterations <= 3)
      ds = std::min(options_.max_step, 1.5 * ds);
    else if (iterations >= 8)
      ds = std::max(options_.min_step, 0.5 * ds);
  }
  branch.message = "max_points reached at p = " + models::FormatValue(node.p);
  return branch;
}

}  // namespace

Branch Continue(const ContinuationSetup& setup, const std::vector<double>& seed,
                const ContinuationOptions& options) {
  models::RequireFinite("start", options.start);
  models::RequireFinite("end", options.end);
  if (options.start == options.end) throw models::ParameterError("end", "must differ from start");
  models::RequirePositive("step", options.step);
  models::RequirePositive("max_step", options.max_step);
  models::RequirePositive("min_step", options.min_step);
  models::RequirePositive("locate_tolerance", options.locate_tolerance);
  if (options.max_points < 2) throw models::ParameterError("max_points", "must be >= 2");
  Continuer continuer(setup, options);
  return continuer.Run(seed);
}

}  // namespace sleigh::analysis
