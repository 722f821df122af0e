// One instance under a controller, stepped the way the server steps it: at every update
// interval the controller sees the state (Update), the integrator advances to the next update
// time with the controller's torque inside the right-hand side, and a discontinuous change of
// the law restarts the integrator's history. Used offline (sleigh-analyze track, tests); the
// server's scheduler does the same per tick.
#pragma once

#include <functional>
#include <vector>

#include "sleigh/control/controller.h"
#include "sleigh/sim/integrator.h"

namespace sleigh::sim {

struct ClosedLoopOptions {
  double update_interval = 0.01;  // [s] controller update and observation period
  IntegratorOptions integrator;
};

// observer(t, x, tau) is called at t0 and after every interval. Stops at t_end or at the first
// integration fault (returned).
AdvanceResult RunClosedLoop(const models::Model& model, control::Controller& controller,
                            const std::vector<double>& x0, double t0, double t_end,
                            const ClosedLoopOptions& options,
                            const std::function<void(double, const double*, double)>& observer);

// As above, continuing from an existing integrator state (for goal changes mid-run).
AdvanceResult ContinueClosedLoop(
    Integrator* integrator, control::Controller& controller, double t_end,
    const ClosedLoopOptions& options,
    const std::function<void(double, const double*, double)>& observer);

}  // namespace sleigh::sim
