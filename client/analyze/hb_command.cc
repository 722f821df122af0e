// sleigh-analyze hb MODEL ...: the limit cycle a periodic torque produces, or the torque for a
// speed (and a path), by harmonic balance (viscous) or shooting (other forced models).
#include <nlohmann/json.hpp>

#include "commands.h"
#include "sleigh/analysis/limit_cycle_error.h"
#include "sleigh/control/harmonic_balance.h"
#include "sleigh/control/shooting.h"
#include "sleigh/control/surrogate_fit.h"
#include "sleigh/models/model.h"

namespace sleigh::analyze {
namespace {

nlohmann::json Report(const control::SolveReport& r) {
  return {{"converged", r.converged},
          {"iterations", r.iterations},
          {"residual", r.residual},
          {"message", r.message}};
}
nlohmann::json SinCycleJson(const control::SinCycle& c) {
  return {{"u_c", c.u_c}, {"A_u", c.A_u},   {"B_u", c.B_u},  {"A_w", c.A_w},
          {"B_w", c.B_w}, {"C_u", c.C_u()}, {"C_w", c.C_w()}};
}

}  // namespace

std::string HbCommand(cli::ArgScanner& args) {
  if (args.done()) throw cli::UsageError("hb needs a MODEL");
  const std::string id = args.Next();
  models::ParamMap params;
  double A = control::kUnset, Omega = 1.0, speed = control::kUnset, K = -1.0, R = control::kUnset;
  std::string path, phase = "aligned";
  while (!args.done()) {
    const std::string arg = args.Next();
    if (arg == "--param")
      cli::ParseAssignments(arg, args.Value(arg), &params);
    else if (arg == "--A")
      A = cli::ParseNumber(arg, args.Value(arg));
    else if (arg == "--Omega")
      Omega = cli::ParseNumber(arg, args.Value(arg));
    else if (arg == "--speed")
      speed = cli::ParseNumber(arg, args.Value(arg));
    else if (arg == "--path")
      path = args.Value(arg);
    else if (arg == "--K")
      K = cli::ParseNumber(arg, args.Value(arg));
    else if (arg == "--R")
      R = cli::ParseNumber(arg, args.Value(arg));
    else if (arg == "--phase")
      phase = args.Value(arg);
    else
      throw cli::UsageError("hb: unknown option '" + arg + "'");
  }
  if (control::IsSet(A) == control::IsSet(speed))
    throw cli::UsageError("hb: give either --A (forward problem) or --speed (inverse problem)");
  if (!path.empty() && path != "line" && path != "circle")
    throw cli::UsageError("--path: '" + path + "', expected line or circle");
  if (path == "circle" && !control::IsSet(R))
    throw cli::UsageError("--path circle needs --R RADIUS");
  if (!path.empty() && !control::IsSet(speed)) throw cli::UsageError("--path needs --speed");
  if (phase != "aligned" && phase != "dissertation")
    throw cli::UsageError("--phase: '" + phase + "', expected aligned or dissertation");
  const auto model = models::MakeModel(id, params);
  nlohmann::json out{{"model", id}, {"Omega", Omega}};

  if (id != "viscous") {
    if (!path.empty())
      throw cli::UsageError("--path: Chapter 4's plan exists for the viscous sleigh only");
    if (control::IsSet(A)) {
      control::PeriodicTorque torque;
      torque.A = A;
      torque.Omega = Omega;
      const auto orbit = control::FindPeriodicOrbit(*model, torque, model->DefaultInitialState());
      out.update({{"method", "shooting"},
                  {"A", A},
                  {"speed", orbit.speed},
                  {"turn_rate", orbit.turn_rate},
                  {"orbit", orbit.z},
                  {"report", Report(orbit.report)}});
    } else {
      const auto plan = control::SolveSpeedByShooting(*model, speed, Omega);
      out.update({{"method", "shooting"},
                  {"speed", speed},
                  {"A", plan.A},
                  {"turn_rate", plan.orbit.turn_rate},
                  {"orbit", plan.orbit.z},
                  {"report", Report(plan.report)}});
    }
    if (!out["report"]["converged"].get<bool>())
      throw std::runtime_error(out["report"]["message"].get<std::string>());
    return out.dump(2) + "\n";
  }

  const auto p = models::ViscousSystem::Table().Apply(model->Params());
  control::SolveReport report;
  if (control::IsSet(A)) {
    const auto sol = control::SolveForward(p, A, Omega);
    out.update({{"method", "harmonic_balance_3_6"},
                {"A", A},
                {"cycle", SinCycleJson(sol.cycle)},
                {"speed", control::AverageSpeed(sol.cycle, Omega)}});
    report = sol.report;
    if (sol.report.converged) {
      // (3.7): against the simulated limit cycle (the text: e = 8.6e-3 for Fig. 3.1, A = 2).
      control::PeriodicTorque torque;
      torque.A = A;
      torque.Omega = Omega;
      const analysis::LimitCycleErrorOptions e_options;
      const auto e = analysis::HarmonicBalanceError(*model, torque, sol.cycle, e_options);
      out["error_3_7"] = {{"e_harmonic", e.e_harmonic},
                          {"e_peak", e.e_peak},
                          {"simulated",
                           {{"u_c", e.simulated.u_c},
                            {"C_u_harmonic", e.simulated.C_u_harmonic},
                            {"C_w_harmonic", e.simulated.C_w_harmonic},
                            {"C_u_peak", e.simulated.C_u_peak},
                            {"C_w_peak", e.simulated.C_w_peak}}},
                          {"settle_periods", e_options.settle_periods}};
    }
  } else if (path.empty()) {
    const auto sol = control::SolveSpeed(p, speed, Omega);
    out.update({{"method", "harmonic_balance_3_6_3_10"},
                {"speed", speed},
                {"A", sol.A},
                {"cycle", SinCycleJson(sol.cycle)}});
    report = sol.report;
  } else {
    const double omega0 = path == "circle" ? speed / R : 0.0;
    const auto ph = phase == "dissertation" ? control::HeadingPhase::Dissertation()
                                            : control::HeadingPhase::MeanOffset(0.0);
    const auto plan =
        control::SolveTracking(p, speed, Omega, K, omega0, control::SineExpansion::kCubic, ph);
    const auto& c = plan.cycle;
    out.update({{"method", "harmonic_balance_ch4"},
                {"path", path},
                {"speed", speed},
                {"K", K},
                {"omega0", omega0},
                {"phase", phase},
                {"tau0", plan.tau0},
                {"A", plan.A},
                {"cycle",
                 {{"u0", c.u0},
                  {"A_u1", c.A_u1},
                  {"B_u1", c.B_u1},
                  {"A_u2", c.A_u2},
                  {"B_u2", c.B_u2},
                  {"A_w1", c.A_w1},
                  {"B_w1", c.B_w1},
                  {"A_w2", c.A_w2},
                  {"B_w2", c.B_w2}}},
                {"chord_speed", control::ChordSpeed(p, c, Omega)}});
    report = plan.report;
  }
  out["report"] = Report(report);
  if (!report.converged) throw std::runtime_error(report.message);
  return out.dump(2) + "\n";
}

std::string FitCommand(cli::ArgScanner& args) {
  double A = control::kUnset, Omega = control::kUnset;
  control::Wave wave = control::Wave::kSin;
  models::ParamMap h;
  while (!args.done()) {
    const std::string arg = args.Next();
    if (arg == "--A")
      A = cli::ParseNumber(arg, args.Value(arg));
    else if (arg == "--Omega")
      Omega = cli::ParseNumber(arg, args.Value(arg));
    else if (arg == "--harmonics")
      cli::ParseAssignments(arg, args.Value(arg), &h);
    else if (arg == "--wave") {
      const std::string w = args.Value(arg);
      if (w == "sin")
        wave = control::Wave::kSin;
      else if (w == "cos")
        wave = control::Wave::kCos;
      else
        throw cli::UsageError("--wave: '" + w + "', expected sin or cos");
    } else {
      throw cli::UsageError("fit: unknown option '" + arg + "'");
    }
  }
  if (!control::IsSet(A) || !control::IsSet(Omega))
    throw cli::UsageError("fit needs --A and --Omega");
  control::SinCycle c;
  for (const auto& [name, value] : h) {
    if (name == "u_c")
      c.u_c = value;
    else if (name == "A_u")
      c.A_u = value;
    else if (name == "B_u")
      c.B_u = value;
    else if (name == "A_w")
      c.A_w = value;
    else if (name == "B_w")
      c.B_w = value;
    else
      throw cli::UsageError("--harmonics: unknown '" + name +
                            "', expected u_c, A_u, B_u, A_w, B_w");
  }
  if (h.size() != 5) throw cli::UsageError("--harmonics needs u_c, A_u, B_u, A_w and B_w");
  const auto fit = control::FitSurrogate(c, A, Omega, wave);
  if (!fit.converged) throw std::runtime_error(fit.message);
  nlohmann::json out{
      {"method", "nnls_3_13"},       {"mb", fit.mb}, {"m", fit.m}, {"c", fit.c},
      {"alpha", fit.alpha},          {"b", fit.b},   {"I", fit.I}, {"residual", fit.residual},
      {"iterations", fit.iterations}};
  return out.dump(2) + "\n";
}

}  // namespace sleigh::analyze
