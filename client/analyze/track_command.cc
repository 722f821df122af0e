// sleigh-analyze track MODEL --goal ...: a closed-loop run under one of the controllers, with
// the controller's per-period measurements beside the trajectory and a summary at the end.
#include <cmath>
#include <memory>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "sleigh/analysis/forced_response.h"
#include "sleigh/control/controller.h"
#include "sleigh/control/goal_grammar.h"
#include "sleigh/sim/closed_loop.h"
#include "trajectory.h"

namespace sleigh::analyze {
namespace {
nlohmann::json NumberOrNull(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}
}  // namespace

std::string TrackCommand(cli::ArgScanner& args) {
  if (args.done()) throw cli::UsageError("track needs a MODEL");
  const std::string id = args.Next();
  models::ParamMap params, init;
  std::string goal_text;
  double t_end = 200.0, dt = 0.1;
  cli::Format format = cli::Format::kCsv;
  sim::ClosedLoopOptions options;
  control::ControllerOptions variant;
  bool efficiency = false;
  while (!args.done()) {
    const std::string arg = args.Next();
    if (arg == "--param")
      cli::ParseAssignments(arg, args.Value(arg), &params);
    else if (arg == "--init")
      cli::ParseAssignments(arg, args.Value(arg), &init);
    else if (arg == "--goal")
      goal_text = args.Value(arg);
    else if (arg == "--t-end")
      t_end = cli::ParseNumber(arg, args.Value(arg));
    else if (arg == "--dt")
      dt = cli::ParseNumber(arg, args.Value(arg));
    else if (arg == "--update")
      options.update_interval = cli::ParseNumber(arg, args.Value(arg));
    else if (arg == "--format")
      format = cli::ParseFormat(args.Value(arg));
    else if (arg == "--efficiency")
      efficiency = true;
    else if (arg == "--plan") {
      const std::string plan = args.Value(arg);
      if (plan != "improved" && plan != "dissertation")
        throw cli::UsageError("--plan: '" + plan + "', expected improved or dissertation");
      variant.dissertation_plan = plan == "dissertation";
    } else if (arg == "--outer-loop") {
      const std::string loop = args.Value(arg);
      if (loop != "on" && loop != "off")
        throw cli::UsageError("--outer-loop: '" + loop + "', expected on or off");
      variant.outer_loop = loop == "on";
    } else
      throw cli::UsageError("track: unknown option '" + arg + "'");
  }
  if (goal_text.empty()) throw cli::UsageError("track needs --goal (see --help for the grammar)");
  if (!(t_end > 0.0) || !(dt > 0.0)) throw cli::UsageError("--t-end and --dt must be > 0");
  if (!(options.update_interval > 0.0 && options.update_interval <= dt))
    throw cli::UsageError("--update must be > 0 and <= --dt");
  if (t_end / dt > 5e6) throw cli::UsageError("--t-end / --dt gives more than 5e6 rows");
  const control::Goal goal = control::ParseGoal(goal_text);
  const auto model = models::MakeModel(id, params);
  const std::vector<double> x0 = models::InitialState(*model, init);
  const auto controller = control::MakeController(*model, goal, 0.0, variant);

  // --efficiency: the integrated model carries the work and position quadratures; the meter
  // closes a window every forcing period of the controller's plan (interpolating between updates).
  const double Omega = controller->Status().Omega;
  if (efficiency && !(Omega > 0.0))
    throw cli::UsageError("--efficiency needs a periodic goal (the plan has no Omega)");
  std::unique_ptr<analysis::QuadratureModel> quadrature;
  std::unique_ptr<analysis::EfficiencyMeter> meter;
  if (efficiency) {
    quadrature = std::make_unique<analysis::QuadratureModel>(*model);
    meter = std::make_unique<analysis::EfficiencyMeter>(*quadrature, 0.0, 2.0 * M_PI / Omega);
  }
  std::vector<std::string> extra{"v_bar", "theta_bar", "e_v", "heading_error", "cross_track"};
  if (efficiency) extra.insert(extra.end(), {"v_net", "E_in", "mu", "E_pos", "mu_pos"});
  TrajectoryRecorder recorder(*model, format, extra);
  const long every = std::max(1L, std::lround(dt / options.update_interval));
  long k = 0;
  double max_tau = 0.0;
  const models::Model& integrated = efficiency ? *quadrature : *model;
  const auto r = sim::RunClosedLoop(
      integrated, *controller, efficiency ? quadrature->Augment(x0) : x0, 0.0, t_end, options,
      [&](double t, const double* x, double tau) {
        max_tau = std::max(max_tau, std::abs(tau));
        if (meter) meter->Add(t, x);
        if (k++ % every != 0) return;
        const control::ControllerStatus s = controller->Status();
        std::vector<double> values{s.measured_speed, s.mean_heading, s.speed_error, s.heading_error,
                                   s.cross_track};
        if (meter)
          values.insert(values.end(), {meter->Speed(), meter->InputEnergy(), meter->Efficiency(),
                                       meter->PositiveInputEnergy(), meter->PositiveEfficiency()});
        recorder.Record(t, x, tau, values);
      });
  if (!r.ok()) throw std::runtime_error("integration failed: " + r.reason);

  const control::ControllerStatus s = controller->Status();
  nlohmann::json plan = nlohmann::json::object();
  for (const auto& [name, value] : s.plan) plan[name] = NumberOrNull(value);
  const nlohmann::json summary{
      {"summary",
       {{"model", id},
        {"goal", s.kind},
        {"method", s.method},
        {"solved", s.solved},
        {"converged", s.converged},
        {"finished", s.finished},
        {"t_end", t_end},
        {"A", s.A},
        {"Omega", s.Omega},
        {"tau0", s.tau0},
        {"max_abs_tau", max_tau},
        {"measured_speed", NumberOrNull(s.measured_speed)},
        {"speed_error", NumberOrNull(s.speed_error)},
        {"mean_heading", NumberOrNull(s.mean_heading)},
        {"heading_error", NumberOrNull(s.heading_error)},
        {"cross_track", NumberOrNull(s.cross_track)},
        {"message", s.message},
        {"variant",
         {{"plan", variant.dissertation_plan ? "dissertation" : "improved"},
          {"outer_loop", variant.outer_loop}}},
        {"plan", plan}}}};
  // JSON lines: the summary is the last object. CSV and tables: a final '#' comment line.
  return recorder.text() + (format == cli::Format::kJsonl ? "" : "# ") + summary.dump() + "\n";
}

}  // namespace sleigh::analyze
