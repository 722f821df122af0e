#include "sleigh/server/planner.h"

#include <cmath>

namespace sleigh::server {
namespace {

using models::ParameterError;

// The largest |tau| an open-loop input reaches.
double PeakTorque(const control::PeriodicTorque& p) { return std::abs(p.tau0) + std::abs(p.A); }

}  // namespace

Plan MakePlan(const PlanRequest& r) {
  Plan plan;
  plan.t0 = r.t0;
  try {
    plan.model = models::MakeModel(r.model, r.params);
  } catch (const ParameterError& e) {
    throw FieldError(ErrorCode::kInvalidParameter, "params.", e);
  }
  const models::Model& model = *plan.model;
  if (!model.actuated())
    throw CommandError(ErrorCode::kNotActuated,
                       "goal: model '" + model.info().id + "' has no actuator");
  const control::PeriodicTorque* open_loop = nullptr;
  if (const auto* p = std::get_if<control::PeriodicGoal>(&r.goal)) open_loop = &p->torque;
  if (const auto* w = std::get_if<control::WellGoal>(&r.goal)) open_loop = &w->resume;
  if (open_loop != nullptr && std::isfinite(PeakTorque(*open_loop)) &&
      PeakTorque(*open_loop) > r.torque_limit)
    throw CommandError(ErrorCode::kTorqueLimit,
                       "goal: |tau0| + |A| = " + models::FormatValue(PeakTorque(*open_loop)) +
                           " N m exceeds the instance's torque limit " +
                           models::FormatValue(r.torque_limit) + " N m");
  try {
    plan.controller = control::MakeController(model, r.goal, r.t0);
  } catch (const ParameterError& e) {
    if (e.name() == "goal") throw CommandError(ErrorCode::kInvalidGoal, "goal: " + Reason(e));
    throw FieldError(ErrorCode::kInvalidGoal, "goal.", e);
  } catch (const std::exception& e) {
    throw CommandError(ErrorCode::kInvalidGoal, std::string("goal: ") + e.what());
  }
  return plan;
}

PlanOutcome RunPlan(uint64_t ticket, const PlanRequest& request) {
  PlanOutcome out;
  out.ticket = ticket;
  try {
    out.plan = MakePlan(request);
  } catch (const CommandError& e) {
    out.result = {e.code(), e.what()};
  } catch (const std::exception& e) {
    out.result = {ErrorCode::kInternal, std::string("planning: unexpected: ") + e.what()};
  }
  return out;
}

ThreadPlanner::ThreadPlanner(Done done) : done_(std::move(done)), thread_([this] { Run(); }) {}

ThreadPlanner::~ThreadPlanner() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    stop_ = true;
    jobs_.clear();
  }
  wake_.notify_one();
  thread_.join();
}

void ThreadPlanner::Submit(uint64_t ticket, PlanRequest request) {
  {
    std::lock_guard<std::mutex> lock(mu_);
    jobs_.emplace_back(ticket, std::move(request));
  }
  wake_.notify_one();
}

void ThreadPlanner::Run() {
  for (;;) {
    std::pair<uint64_t, PlanRequest> job;
    {
      std::unique_lock<std::mutex> lock(mu_);
      wake_.wait(lock, [this] { return stop_ || !jobs_.empty(); });
      if (stop_) return;
      job = std::move(jobs_.front());
      jobs_.pop_front();
    }
    PlanOutcome outcome = RunPlan(job.first, job.second);
    {
      std::lock_guard<std::mutex> lock(mu_);
      if (stop_) return;  // the owner is going away: nobody to hand it to
    }
    done_(std::move(outcome));
  }
}

}  // namespace sleigh::server
