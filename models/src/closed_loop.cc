#include "sleigh/sim/closed_loop.h"

#include <cmath>

namespace sleigh::sim {

AdvanceResult ContinueClosedLoop(
    Integrator* integrator, control::Controller& controller, double t_end,
    const ClosedLoopOptions& options,
    const std::function<void(double, const double*, double)>& observer) {
  auto torque = [&controller](double t, const double* x) { return controller.Torque(t, x); };
  const double t_start = integrator->time();
  const long steps =
      static_cast<long>(std::ceil((t_end - t_start) / options.update_interval - 1e-9));
  if (controller.Update(t_start, integrator->state())) integrator->MarkDiscontinuity();
  if (observer)
    observer(t_start, integrator->state(), controller.Torque(t_start, integrator->state()));
  for (long k = 1; k <= steps; ++k) {
    const double t = std::min(t_end, t_start + k * options.update_interval);
    const AdvanceResult r = integrator->AdvanceTo(t, torque);
    if (!r.ok()) return r;
    if (controller.Update(t, integrator->state())) integrator->MarkDiscontinuity();
    if (observer) observer(t, integrator->state(), controller.Torque(t, integrator->state()));
  }
  return {};
}

AdvanceResult RunClosedLoop(const models::Model& model, control::Controller& controller,
                            const std::vector<double>& x0, double t0, double t_end,
                            const ClosedLoopOptions& options,
                            const std::function<void(double, const double*, double)>& observer) {
  Integrator integrator(model, options.integrator);
  integrator.Reset(t0, x0);
  return ContinueClosedLoop(&integrator, controller, t_end, options, observer);
}

}  // namespace sleigh::sim
