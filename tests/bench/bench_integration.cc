// Integration benchmark: simulated seconds per wall second for every catalogue model, through
// our CVODE adapter (closed form and engine paths), beside a bare CVODE loop over the closed-form
// right-hand side in the same process with the same method, tolerances and output schedule
// (a stop time every 10 ms, as the server ticks). Prints JSON. Not a test: no pass/fail.
#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "bench_util.h"
#include "sleigh/control/periodic.h"
#include "sleigh/models/catalogue_systems.h"
#include "sleigh/models/model.h"
#include "sleigh/sim/integrator.h"

namespace sleigh {
namespace {

constexpr double kHorizon = 200.0;  // [s] simulated per run
constexpr double kTick = 0.01;      // [s] output/stop-time interval
constexpr int kRepeats = 7;         // rounds; each runs the compared variants back to back

// The input each model is benchmarked under (the dissertation's figure inputs).
control::PeriodicTorque InputFor(const std::string& id) {
  control::PeriodicTorque t;
  if (id == "viscous") t.A = 2.0, t.Omega = 1.0;  // Fig. 3.1
  if (id == "elastic_rotor") t.A = 0.5, t.Omega = 1.0;
  if (id == "two_link" || id == "one_link")
    t.A = 15.0, t.Omega = 20.0, t.wave = control::Wave::kCos;                     // Fig. 7.2a
  if (id == "compliant") t.A = 1.5, t.Omega = 1.5, t.wave = control::Wave::kCos;  // Fig. 8.4
  if (id == "kresling") t.A = 100.0, t.Omega = 1.0;                               // Fig. 8.11
  return t;
}

sim::IntegratorOptions Options() {
  sim::IntegratorOptions o;  // the adapter's defaults: Adams, rtol 1e-8, atol 1e-10
  o.max_steps_per_call = 1000000;
  return o;
}

// Our adapter: Model (virtual) + Integrator (stop time per tick) + FunctionRef torque.
double AdapterSeconds(const models::Model& model, const control::PeriodicTorque& input) {
  return bench::MedianSeconds(1, [&] {
    sim::Integrator integrator(model, Options());
    integrator.Reset(0.0, model.DefaultInitialState());
    auto tau = [&input](double t, const double*) { return input(t); };
    const long ticks = std::lround(kHorizon / kTick);
    for (long k = 1; k <= ticks; ++k) integrator.AdvanceTo(k * kTick, tau);
  });
}

// The bare loop: CVODE straight over System::ClosedForm and the kinematic map.
template <class System>
struct Bare {
  typename System::Params params;
  control::PeriodicTorque input;

  static int Rhs(realtype t, N_Vector y, N_Vector ydot, void* user) {
    const auto* self = static_cast<const Bare*>(user);
    constexpr int nq = System::kNq, nv = System::kNv;
    const Eigen::Map<const models::Vec<double, nq>> q(N_VGetArrayPointer(y));
    const Eigen::Map<const models::Vec<double, nv>> v(N_VGetArrayPointer(y) + nq);
    double* out = N_VGetArrayPointer(ydot);
    models::Vec<double, nv> v_dot;
    double lambda;
    System::ClosedForm(self->params, q, v, self->input(t), &v_dot, &lambda);
    Eigen::Map<models::Vec<double, nq>> q_dot(out);
    Eigen::Map<models::Vec<double, nv>> v_dot_out(out + nq);
    q_dot = System::template KinematicMap<double>(self->params, q) * v;
    v_dot_out = v_dot;
    return 0;
  }

  double Seconds(const std::vector<double>& x0) {
    return bench::MedianSeconds(1, [&] {
      SUNContext ctx;
      SUNContext_Create(nullptr, &ctx);
      const int n = System::kNq + System::kNv;
      N_Vector y = N_VNew_Serial(n, ctx);
      for (int i = 0; i < n; ++i) N_VGetArrayPointer(y)[i] = x0[i];
      void* mem = CVodeCreate(CV_ADAMS, ctx);
      CVodeInit(mem, &Bare::Rhs, 0.0, y);
      CVodeSetUserData(mem, this);
      CVodeSStolerances(mem, Options().rtol, Options().atol);
      CVodeSetMaxNumSteps(mem, Options().max_steps_per_call);
      SUNNonlinearSolver nls = SUNNonlinSol_FixedPoint(y, 0, ctx);
      CVodeSetNonlinearSolver(mem, nls);
      realtype t = 0.0;
      const long ticks = std::lround(kHorizon / kTick);
      for (long k = 1; k <= ticks; ++k) {
        CVodeSetStopTime(mem, k * kTick);
        CVode(mem, k * kTick, y, &t, CV_NORMAL);
      }
      CVodeFree(&mem);
      SUNNonlinSolFree(nls);
      N_VDestroy(y);
      SUNContext_Free(&ctx);
    });
  }
};

template <class System>
double BareSeconds(const models::Model& model, const control::PeriodicTorque& input) {
  Bare<System> bare{System::Table().Apply(model.Params()), input};
  return bare.Seconds(model.DefaultInitialState());
}

// Cost of one right-hand side evaluation [ns], over a fixed set of states.
double RhsNanoseconds(const models::Model& model) {
  const int n = model.nx(), evaluations = 200000;
  std::vector<double> x = model.DefaultInitialState(), xdot(n);
  for (int i = 3; i < n; ++i) x[i] += 0.1 * i;  // away from rest, where terms vanish
  volatile double sink = 0.0;
  const double seconds = bench::MedianSeconds(kRepeats, [&] {
    double lambda = 0.0;
    for (int k = 0; k < evaluations; ++k) {
      x[n - 1] += 1e-9;
      model.Derivatives(x.data(), 0.3, xdot.data(), &lambda);
      sink = sink + xdot[n - 1] + lambda;
    }
  });
  return 1e9 * seconds / evaluations;
}

using BareFn = double (*)(const models::Model&, const control::PeriodicTorque&);
std::map<std::string, BareFn> BareLoops() {
  std::map<std::string, BareFn> loops;
  models::ForEachClosedFormSystem([&loops](const std::string& id, auto tag) {
    using System = typename decltype(tag)::type;
    loops[id] = &BareSeconds<System>;
  });
  return loops;
}

}  // namespace
}  // namespace sleigh

int main() {
  using namespace sleigh;
  nlohmann::json out{{"benchmark", "integration"},
                     {"horizon_s", kHorizon},
                     {"tick_s", kTick},
                     {"repeats", kRepeats},
                     {"method", "Adams, fixed point, rtol 1e-8, atol 1e-10, stop time every tick"}};
  const auto bare_loops = BareLoops();
  for (const auto& info : models::Catalogue()) {
    const auto input = InputFor(info.id);
    nlohmann::json entry{{"id", info.id}, {"A", input.A}, {"Omega", input.Omega}};
    // Rounds interleave the variants so that load changes hit them alike; medians per variant,
    // and the spread of the per-round ratio says how much to trust the figure.
    const auto engine = models::MakeModel(info.id, {}, models::EvalPath::kEngine);
    std::unique_ptr<models::Model> closed_model;
    if (info.has_closed_form)
      closed_model = models::MakeModel(info.id, {}, models::EvalPath::kClosedForm);
    const auto bare = bare_loops.find(info.id);
    std::vector<double> t_closed, t_bare, t_engine, r_bare, r_engine;
    for (int round = 0; round < kRepeats; ++round) {
      t_engine.push_back(AdapterSeconds(*engine, input));
      if (closed_model) {
        t_closed.push_back(AdapterSeconds(*closed_model, input));
        r_engine.push_back(t_closed.back() / t_engine.back());
        if (bare != bare_loops.end()) {
          t_bare.push_back(bare->second(*closed_model, input));
          r_bare.push_back(t_bare.back() / t_closed.back());
        }
      }
    }
    auto spread = [](std::vector<double> v) {
      std::sort(v.begin(), v.end());
      return nlohmann::json{{"min", v.front()}, {"max", v.back()}};
    };
    entry["engine_sim_s_per_wall_s"] = kHorizon / bench::Median(t_engine);
    entry["engine_rhs_ns"] = RhsNanoseconds(*engine);
    if (closed_model) {
      entry["closed_form_sim_s_per_wall_s"] = kHorizon / bench::Median(t_closed);
      entry["closed_form_rhs_ns"] = RhsNanoseconds(*closed_model);
      entry["engine_over_closed_form"] = bench::Median(r_engine);
      entry["engine_over_closed_form_spread"] = spread(r_engine);
      if (!t_bare.empty()) {
        entry["bare_cvode_sim_s_per_wall_s"] = kHorizon / bench::Median(t_bare);
        entry["adapter_over_bare"] = bench::Median(r_bare);
        entry["adapter_over_bare_spread"] = spread(r_bare);
      }
    }
    out["models"].push_back(entry);
  }
  std::printf("%s\n", out.dump(2).c_str());
}
