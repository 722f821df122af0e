// A sweep: a grid over forcing, parameters and initial states, each point an independent forced
// simulation measured by MeasureForcedResponse (forced_response.h). Pure: the grid's points,
// their columns and the evaluation of one point; spreading points over threads, progress and
// the resumable output file belong to the program (client/analyze/sweep_command.cc).
//
// Axis names:
//   A, Omega, tau0, phi   the periodic torque tau = tau0 + A sin|cos(Omega t + phi)
//   settle                settle_time [s] of the measurement (forced_response.h)
//   param.NAME            a model parameter (either parameter set of a scaled model)
//   init.NAME             an entry of the initial state (a name of the model's state)
// Points are numbered 0 .. count-1 in row-major order of the axes (the last axis varies
// fastest). Each point's row: index, the axis values, ok (1, or 0 when the point failed: an
// invalid parameter there or an integration fault), v_net, E_in, mu, E_pos, mu_pos, turn_rate
// (forced_response.h), then mean_NAME
// and final_NAME for every requested state name. A failed point has NaN measurements.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "sleigh/analysis/forced_response.h"
#include "sleigh/control/periodic.h"
#include "sleigh/models/model.h"

namespace sleigh::analysis {

struct SweepAxis {
  std::string name;
  std::vector<double> values;  // at least one
};

struct SweepSpec {
  std::string model_id;
  models::ParamMap params;  // fixed parameters
  models::ParamMap init;    // fixed initial-state entries (over the model's default state)
  models::EvalPath path = models::EvalPath::kClosedForm;
  control::PeriodicTorque torque;  // the forcing the axes modify
  ForcedResponseOptions response;
  std::vector<SweepAxis> axes;
  std::vector<std::string> means;   // state names: window means
  std::vector<std::string> finals;  // state names: values at the end of the measurement
};

// Checks names (axes, means, finals) against the model and that the first and the last point
// can be built; throws models::ParameterError naming the problem.
void Validate(const SweepSpec& spec);

std::size_t PointCount(const SweepSpec& spec);
// The axis values of point `index` (one per axis).
std::vector<double> PointValues(const SweepSpec& spec, std::size_t index);
// Column names of a row.
std::vector<std::string> SweepColumns(const SweepSpec& spec);
// The row of point `index`: pure, deterministic, independent of every other point.
std::vector<double> EvaluatePoint(const SweepSpec& spec, std::size_t index);

}  // namespace sleigh::analysis
