// A planner a server-core test runs by hand: keeps the requests and plans the oldest when told,
// handing the outcome to the world as ServerLoop does. Shared by world_test.cc and
// request_keys_test.cc.
#pragma once

#include <gtest/gtest.h>

#include <deque>
#include <memory>
#include <utility>

#include "sleigh/server/planner.h"
#include "sleigh/server/world.h"

namespace sleigh::server::testing {

class ManualPlanner : public Planner {
 public:
  void Submit(uint64_t ticket, PlanRequest request) override {
    jobs.emplace_back(ticket, std::move(request));
  }
  void FinishOne(World& world, double wall_now) {
    ASSERT_FALSE(jobs.empty());
    auto [ticket, request] = std::move(jobs.front());
    jobs.pop_front();
    world.Handle(PlanDone{std::make_shared<PlanOutcome>(RunPlan(ticket, request))}, std::nullopt,
                 wall_now);
  }
  std::deque<std::pair<uint64_t, PlanRequest>> jobs;
};

}  // namespace sleigh::server::testing
