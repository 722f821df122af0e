#include "sleigh/analysis/sweep.h"

#include <cmath>
#include <limits>
#include <memory>

namespace sleigh::analysis {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

bool StartsWith(const std::string& s, const char* prefix) { return s.rfind(prefix, 0) == 0; }

bool IsForcing(const std::string& name) {
  return name == "A" || name == "Omega" || name == "tau0" || name == "phi" || name == "settle";
}

// Everything one point needs, from the spec and the point's axis values.
struct PointSetup {
  models::ParamMap params, init;
  control::PeriodicTorque torque;
  ForcedResponseOptions response;
};

PointSetup Setup(const SweepSpec& spec, const std::vector<double>& values) {
  PointSetup s{spec.params, spec.init, spec.torque, spec.response};
  for (std::size_t a = 0; a < spec.axes.size(); ++a) {
    const std::string& name = spec.axes[a].name;
    const double v = values[a];
    if (name == "A")
      s.torque.A = v;
    else if (name == "Omega")
      s.torque.Omega = v;
    else if (name == "tau0")
      s.torque.tau0 = v;
    else if (name == "phi")
      s.torque.phi = v;
    else if (name == "settle")
      s.response.settle_time = v;
    else if (StartsWith(name, "param."))
      s.params[name.substr(6)] = v;
    else if (StartsWith(name, "init."))
      s.init[name.substr(5)] = v;
  }
  return s;
}

}  // namespace

std::size_t PointCount(const SweepSpec& spec) {
  std::size_t count = 1;
  for (const auto& axis : spec.axes) count *= axis.values.size();
  return count;
}

std::vector<double> PointValues(const SweepSpec& spec, std::size_t index) {
  std::vector<double> values(spec.axes.size());
  for (std::size_t a = spec.axes.size(); a-- > 0;) {
    const std::size_t n = spec.axes[a].values.size();
    values[a] = spec.axes[a].values[index % n];
    index /= n;
  }
  return values;
}

std::vector<std::string> SweepColumns(const SweepSpec& spec) {
  std::vector<std::string> columns{"index"};
  for (const auto& axis : spec.axes) columns.push_back(axis.name);
  for (const char* c : {"ok", "v_net", "E_in", "mu", "E_pos", "mu_pos", "turn_rate"})
    columns.push_back(c);
  for (const auto& name : spec.means) columns.push_back("mean_" + name);
  for (const auto& name : spec.finals) columns.push_back("final_" + name);
  return columns;
}

void Validate(const SweepSpec& spec) {
  const auto model = models::MakeModel(spec.model_id, spec.params, spec.path);
  if (!model->actuated())
    throw models::ParameterError("model", "'" + spec.model_id + "' has no actuator to force");
  if (spec.axes.empty()) throw models::ParameterError("axis", "a sweep needs at least one axis");
  for (const auto& axis : spec.axes) {
    if (axis.values.empty()) throw models::ParameterError(axis.name, "axis has no values");
    for (double v : axis.values) models::RequireFinite(axis.name.c_str(), v);
    const bool known =
        IsForcing(axis.name) ||
        (StartsWith(axis.name, "init.") && model->IndexOf(axis.name.substr(5)) >= 0) ||
        StartsWith(axis.name, "param.");
    if (!known)
      throw models::ParameterError(axis.name,
                                   "not an axis: use A, Omega, tau0, phi, settle, "
                                   "param.NAME or init.NAME (a state of '" +
                                       spec.model_id + "')");
    for (const auto& other : spec.axes)
      if (&other != &axis && other.name == axis.name)
        throw models::ParameterError(axis.name, "axis given twice");
  }
  for (const auto* names : {&spec.means, &spec.finals})
    for (const auto& name : *names)
      if (model->IndexOf(name) < 0)
        throw models::ParameterError(name, "not a state of '" + spec.model_id + "'");
  // The first and the last point must build (a parameter axis out of range fails here).
  for (const std::size_t index : {std::size_t{0}, PointCount(spec) - 1}) {
    const PointSetup s = Setup(spec, PointValues(spec, index));
    const auto m = models::MakeModel(spec.model_id, s.params, spec.path);
    models::InitialState(*m, s.init);
    control::Validate(s.torque);
  }
}

std::vector<double> EvaluatePoint(const SweepSpec& spec, std::size_t index) {
  const std::vector<double> values = PointValues(spec, index);
  std::vector<double> row{static_cast<double>(index)};
  row.insert(row.end(), values.begin(), values.end());
  const std::size_t n_out = 7 + spec.means.size() + spec.finals.size();
  ForcedResponse r;
  std::unique_ptr<models::Model> model;
  try {
    const PointSetup s = Setup(spec, values);
    model = models::MakeModel(spec.model_id, s.params, spec.path);
    r = MeasureForcedResponse(*model, s.torque, models::InitialState(*model, s.init), s.response);
  } catch (const models::ParameterError&) {
    r.ok = false;  // this point's parameters are invalid: a failed point, not a failed sweep
  }
  if (!r.ok) {
    row.push_back(0.0);
    row.resize(row.size() + n_out - 1, kNaN);
    return row;
  }
  row.insert(row.end(), {1.0, r.speed, r.input_energy, r.efficiency, r.positive_input_energy,
                         r.positive_efficiency, r.turn_rate});
  for (const auto& name : spec.means) row.push_back(r.means[model->IndexOf(name)]);
  for (const auto& name : spec.finals) row.push_back(r.final_state[model->IndexOf(name)]);
  return row;
}

}  // namespace sleigh::analysis
