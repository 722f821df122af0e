// JSON and CSV renderings of the analyses' results, shared by `equilibria` and `continue`.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "sleigh/analysis/equilibrium.h"
#include "sleigh/cli/args.h"
#include "sleigh/models/model.h"

namespace sleigh::analyze {

// null for a non-finite number (JSON has no NaN).
nlohmann::json Number(double v);
// {"u": .., "omega1": .., ...}: the reduced state (shape and velocities) by name.
nlohmann::json StateJson(const models::Model& model, const std::vector<double>& x);
// [[re, im], ...]
nlohmann::json EigenvaluesJson(const analysis::Spectrum& s);
// The fixed point with its spectrum and motion.
nlohmann::json EquilibriumJson(const models::Model& model, const analysis::Equilibrium& eq);

// CSV columns and row of a fixed point: the reduced state, energy, motion, sigma, counts and
// the eigenvalues (re_i, im_i for i = 1..k).
std::vector<std::string> EquilibriumColumns(const models::Model& model, int eigenvalues);
std::vector<double> EquilibriumRow(const analysis::Equilibrium& eq, int eigenvalues);

// "a:b:n" (n points from a to b inclusive) or "v1,v2,...". `what` names the option.
std::vector<double> ParseValues(const std::string& what, const std::string& text);

// json | csv
enum class ResultFormat { kJson, kCsv };
ResultFormat ParseResultFormat(const std::string& text);

}  // namespace sleigh::analyze
