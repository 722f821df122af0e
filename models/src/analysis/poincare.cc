#include "sleigh/analysis/poincare.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "sleigh/models/params.h"

namespace sleigh::analysis {
namespace {

void Validate(const models::Model& model, const std::vector<double>& x0, const Section& s,
              const PoincareOptions& o) {
  using models::ParameterError;
  if (static_cast<int>(x0.size()) != model.nx())
    throw ParameterError("x0", "needs " + std::to_string(model.nx()) + " entries");
  if (s.coordinate < 0 || s.coordinate >= model.nx())
    throw ParameterError("section", "coordinate index out of range");
  if (!std::isfinite(s.value)) throw ParameterError("section", "value must be finite");
  if (!(std::isfinite(s.period) && s.period >= 0.0))
    throw ParameterError("period", "must be >= 0 (0 = a single value)");
  if (!(std::isfinite(o.transient) && o.transient >= 0.0))
    throw ParameterError("transient", "must be >= 0");
  if (!(std::isfinite(o.t_end) && o.t_end > o.transient))
    throw ParameterError("t_end", "must be finite and after the transient");
  if (o.max_points < 0) throw ParameterError("max_points", "must be >= 0 (0 = no limit)");
  sim::Validate(o.integrator);
}

bool Wanted(Crossing c, int direction) {
  if (direction == 0) return false;
  if (c == Crossing::kBoth) return true;
  return (c == Crossing::kIncreasing) == (direction > 0);
}

}  // namespace

PoincareResult PoincareMap(const models::Model& model, const std::vector<double>& x0,
                           const Section& section, const PoincareOptions& options,
                           sim::TorqueFn torque) {
  Validate(model, x0, section, options);
  const int i = section.coordinate;
  const double c = section.value, P = section.period;
  const bool periodic = P > 0.0;
  // The sheets around x_i (header): g_0 = x_i - lower, g_1 = x_i - upper. A start on a sheet is
  // not a crossing: the window then spans the sheets on either side of it.
  double lower = c, upper = c;
  if (periodic) {
    const double k = std::round((x0[i] - c) / P);
    const bool on_sheet = std::abs((x0[i] - c) / P - k) < 1e-12 * std::max(1.0, std::abs(k));
    const double below = on_sheet ? k - 1.0 : std::floor((x0[i] - c) / P);
    lower = c + below * P;
    upper = c + (on_sheet ? k + 1.0 : below + 1.0) * P;
  }
  sim::Integrator integrator(model, options.integrator);
  integrator.Reset(0.0, x0);
  integrator.SetRoots(periodic ? 2 : 1,
                      [i, &lower, &upper, periodic](double, const double* x, double* g) {
                        g[0] = x[i] - lower;
                        if (periodic) g[1] = x[i] - upper;
                      });

  PoincareResult result;
  double last_crossing = std::numeric_limits<double>::quiet_NaN();
  while (integrator.time() < options.t_end) {
    const sim::AdvanceResult r = integrator.AdvanceTo(options.t_end, torque);
    if (!r.ok())
      throw std::runtime_error("integration failed at t = " + std::to_string(integrator.time()) +
                               ": " + r.reason);
    if (!r.root) break;  // reached t_end
    const std::vector<int>& found = integrator.roots_found();
    int direction = 0;
    if (!periodic) {
      direction = found[0];
    } else if (found[1] > 0) {  // up through upper: the window moves up to [upper, upper + P]
      direction = 1;
      lower = upper;
      upper += P;
    } else if (found[0] < 0) {  // down through lower
      direction = -1;
      upper = lower;
      lower -= P;
    }
    if (!Wanted(section.crossing, direction)) continue;
    const double* x = integrator.state();
    const double t = integrator.time();
    if (t >= options.transient) {
      PoincarePoint point;
      point.t = t;
      point.return_time = t - last_crossing;
      point.direction = direction;
      point.x.assign(x, x + model.nx());
      result.points.push_back(std::move(point));
      if (options.max_points > 0 && static_cast<long>(result.points.size()) >= options.max_points)
        break;
    }
    last_crossing = t;
  }
  result.t_end = integrator.time();
  return result;
}

PoincareResult PoincareMap(const models::Model& model, const std::vector<double>& x0,
                           const Section& section, const PoincareOptions& options) {
  const auto no_torque = [](double, const double*) { return 0.0; };
  return PoincareMap(model, x0, section, options, no_torque);
}

}  // namespace sleigh::analysis
