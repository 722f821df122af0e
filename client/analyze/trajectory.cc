#include "trajectory.h"

namespace sleigh::analyze {
namespace {
std::vector<std::string> Columns(const models::Model& model,
                                 const std::vector<std::string>& extra) {
  std::vector<std::string> columns{"t"};
  for (const auto& name : model.StateNames()) columns.push_back(name);
  for (const char* c : {"tau", "lambda", "energy"}) columns.push_back(c);
  columns.insert(columns.end(), extra.begin(), extra.end());
  return columns;
}
}  // namespace

TrajectoryRecorder::TrajectoryRecorder(const models::Model& model, cli::Format format,
                                       std::vector<std::string> extra)
    : model_(model), writer_(format, Columns(model, extra)), xdot_(model.nx()) {
  for (const auto& c : model.info().q) periodic_.push_back(c.periodic);
  for (const auto& c : model.info().v) periodic_.push_back(c.periodic);
  row_.resize(4 + model.nx() + extra.size());
}

void TrajectoryRecorder::Record(double t, const double* x, double tau,
                                const std::vector<double>& extra) {
  const int nx = model_.nx();
  row_[0] = t;
  for (int i = 0; i < nx; ++i) row_[1 + i] = periodic_[i] ? models::WrapAngle(x[i]) : x[i];
  double lambda = 0.0;
  model_.Derivatives(x, tau, xdot_.data(), &lambda);
  row_[1 + nx] = tau;
  row_[2 + nx] = lambda;
  row_[3 + nx] = model_.Energy(x);
  for (size_t k = 0; k < extra.size(); ++k) row_[4 + nx + k] = extra[k];
  writer_.Row(row_);
}

}  // namespace sleigh::analyze
