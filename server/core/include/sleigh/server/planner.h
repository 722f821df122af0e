// Building a server-side controller (control::MakeController) can take long: a shooting speed
// plan (speed goals on the models whose ModelInfo::control.speed says kShooting) integrates many
// forcing periods with CVODE inside KINSOL, 0.2-0.9 s on this machine. The simulation thread never
// waits for that while the world runs: it hands a PlanRequest to a Planner and applies the finished
// Plan when it comes back (ServerLoop posts it into its command queue as a PlanDone).
//
// MakePlan is the one function that builds controllers for the server. It touches nothing but
// its argument: it makes its own model from (catalogue id, parameters), so it may run on any
// thread while the instance's own model is being integrated.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <utility>

#include "sleigh/control/controller.h"
#include "sleigh/models/model.h"
#include "sleigh/server/types.h"

namespace sleigh::server {

struct PlanRequest {
  std::string model;          // catalogue id
  models::ParamMap params;    // the instance's full (physical) parameter set
  control::Goal goal;         // not NoGoal
  double t0 = 0.0;            // [s] simulated time the goal counts from (its forcing phase)
  double torque_limit = 0.0;  // [N m] an open-loop input must stay within it
};

struct Plan {
  // Declared in dependency order: the controller may refer to the model it was built on.
  std::unique_ptr<models::Model> model;
  std::unique_ptr<control::Controller> controller;
  double t0 = 0.0;  // [s] the request's t0 (a checkpoint plans the same request again)
};

// Builds the controller for `request`. Throws CommandError: INVALID_PARAMETER (the parameters),
// NOT_ACTUATED, TORQUE_LIMIT (an open-loop peak above the limit), INVALID_GOAL (goal fields, a
// goal the model cannot follow, a plan that does not converge).
Plan MakePlan(const PlanRequest& request);

// What comes back for a submitted request: the plan, or the typed error MakePlan threw.
struct PlanOutcome {
  uint64_t ticket = 0;
  Result result;  // ok: `plan` holds the controller
  Plan plan;
};
// MakePlan without throwing.
PlanOutcome RunPlan(uint64_t ticket, const PlanRequest& request);

class Planner {
 public:
  virtual ~Planner() = default;
  // Plans `request` later; the outcome carries `ticket`. Outcomes come back in submission order.
  virtual void Submit(uint64_t ticket, PlanRequest request) = 0;
};

// One worker thread that plans the requests one after the other, in submission order, and hands
// each outcome to `done` on that thread.
class ThreadPlanner final : public Planner {
 public:
  using Done = std::function<void(PlanOutcome)>;
  explicit ThreadPlanner(Done done);
  // Drops the requests not started yet, waits for the one in progress (a plan cannot be
  // interrupted; at most about a second) and joins.
  ~ThreadPlanner() override;
  ThreadPlanner(const ThreadPlanner&) = delete;
  ThreadPlanner& operator=(const ThreadPlanner&) = delete;

  void Submit(uint64_t ticket, PlanRequest request) override;

 private:
  void Run();

  Done done_;
  std::mutex mu_;
  std::condition_variable wake_;
  std::deque<std::pair<uint64_t, PlanRequest>> jobs_;
  bool stop_ = false;
  std::thread thread_;  // last: starts after everything it uses exists
};

}  // namespace sleigh::server
