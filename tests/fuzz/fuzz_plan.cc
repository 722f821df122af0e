// Fuzz target: the controller plan inputs (sleigh/server/planner.h MakePlan), what a goal request
// hands the planner: a catalogue model with its parameters, the goal with every field a double
// (the wire carries any double, NaN and infinities included), the start time t0 and the torque
// limit. Input: bytes read by FuzzedDataProvider; each field takes its usual value unless the
// input replaces it, so most inputs are near-valid plans and the planners themselves run.
// Findings: a sanitizer report, an exception other than CommandError (MakePlan's contract), or a
// plan that does not end (run.sh's -timeout, wall time, set far above what a shooting plan takes
// under the sanitizers; how long plans take is measured without them, not here).
#include <fuzzer/FuzzedDataProvider.h>

#include <cstdint>
#include <string>

#include "sleigh/models/model.h"
#include "sleigh/server/planner.h"

namespace {

namespace control = sleigh::control;
namespace server = sleigh::server;

// The usual value, or one the input picks (about one field in four).
double Field(FuzzedDataProvider& in, double usual) {
  if (in.ConsumeIntegral<uint8_t>() < 192) return usual;
  switch (in.ConsumeIntegralInRange<int>(0, 2)) {
    case 0:
      return in.ConsumeFloatingPoint<double>();
    case 1:
      return usual * in.ConsumeFloatingPointInRange<double>(-4.0, 4.0);
    default:
      return control::kUnset;
  }
}

control::PeriodicTorque Periodic(FuzzedDataProvider& in) {
  control::PeriodicTorque p;
  p.A = Field(in, 2.0);
  p.Omega = Field(in, 1.0);
  p.tau0 = Field(in, 0.0);
  p.phi = Field(in, 0.0);
  p.wave = in.ConsumeBool() ? control::Wave::kSin : control::Wave::kCos;
  return p;
}

control::Path PathOf(FuzzedDataProvider& in) {
  switch (in.ConsumeIntegralInRange<int>(0, 2)) {
    case 0:
      return control::LinePath{Field(in, 0.0), Field(in, 0.0), Field(in, 0.0)};
    case 1:
      return control::CirclePath{Field(in, 0.0), Field(in, 0.0), Field(in, 1.0), in.ConsumeBool()};
    default: {
      control::WaypointPath w;
      const int n = in.ConsumeIntegralInRange<int>(0, 8);
      for (int i = 0; i < n; ++i)
        w.points.push_back({Field(in, 2.0 * i), Field(in, (i % 2) * 1.0)});
      return w;
    }
  }
}

control::Goal GoalOf(FuzzedDataProvider& in) {
  switch (in.ConsumeIntegralInRange<int>(1, 4)) {  // NoGoal never reaches the planner
    case 1:
      return control::PeriodicGoal{Periodic(in)};
    case 2: {
      control::SpeedHeadingGoal g;
      g.speed = Field(in, 0.2);
      g.heading = in.ConsumeBool() ? control::kUnset : Field(in, 1.0);
      g.Omega = Field(in, 1.0);
      g.law =
          in.ConsumeBool() ? control::HeadingLaw::kProportional : control::HeadingLaw::kIntegral;
      g.gain = Field(in, control::kUnset);
      return g;
    }
    case 3: {
      control::PathGoal g;
      g.path = PathOf(in);
      g.speed = Field(in, 0.2);
      g.lookahead = Field(in, 2.0);
      g.Omega = Field(in, 1.0);
      g.gain = Field(in, -1.0);
      g.end = in.ConsumeBool() ? control::PathEnd::kStop : control::PathEnd::kHoldHeading;
      return g;
    }
    default: {
      control::WellGoal g;
      g.well = in.ConsumeIntegralInRange<int>(-1, 2);
      g.Kp = Field(in, control::kUnset);
      g.Kd = Field(in, control::kUnset);
      g.tolerance = Field(in, 0.01);
      g.rate_tolerance = Field(in, control::kUnset);
      g.resume = Periodic(in);
      return g;
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  FuzzedDataProvider in(data, size);
  const auto& catalogue = sleigh::models::Catalogue();
  const auto& info = catalogue[in.ConsumeIntegralInRange<size_t>(0, catalogue.size() - 1)];
  server::PlanRequest r;
  r.model = info.id;
  for (const auto& p : info.params) r.params[p.name] = Field(in, p.default_value);
  r.torque_limit = Field(in, 100.0);
  r.t0 = Field(in, 0.0);
  r.goal = GoalOf(in);
  try {
    (void)server::MakePlan(r);
  } catch (const server::CommandError&) {
  }
  return 0;
}
