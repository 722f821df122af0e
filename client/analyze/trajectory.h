// Trajectory rows shared by `simulate` and `track`: t, the model's state (periodic angles
// wrapped), tau, lambda, energy, then any extra columns.
#pragma once

#include <string>
#include <vector>

#include "sleigh/cli/table_writer.h"
#include "sleigh/models/model.h"

namespace sleigh::analyze {

class TrajectoryRecorder {
 public:
  TrajectoryRecorder(const models::Model& model, cli::Format format,
                     std::vector<std::string> extra = {});
  void Record(double t, const double* x, double tau, const std::vector<double>& extra = {});
  const std::string& text() const { return writer_.text(); }

 private:
  const models::Model& model_;
  std::vector<bool> periodic_;
  cli::TableWriter writer_;
  std::vector<double> row_, xdot_;
};

}  // namespace sleigh::analyze
