// The plan queue alone: which ids are held while their plan is in flight, the order and the
// bound of the commands waiting behind a plan, their release (and a new plan started by one of
// them), tickets that are not ours. (world_test.cc: the same rules through the World.)
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "sleigh/server/plan_queue.h"

namespace sleigh::server {
namespace {

PlanQueue::Pending Planning(const std::string& id,
                            PlanQueue::Pending::Kind kind = PlanQueue::Pending::Kind::kGoal) {
  PlanQueue::Pending p;
  p.kind = kind;
  p.id = id;
  return p;
}

// A torque request for `id` whose reply goes to request `seq`: tells waiting commands apart.
PlanQueue::Waiting Torque(const std::string& id, uint64_t seq) {
  RequestOrigin origin;
  origin.seq = seq;
  return {TorqueCommand{id, 0.1, TorqueSource::kRequest}, origin};
}

// The seqs of the commands released for `id`, in release order.
std::vector<uint64_t> Released(PlanQueue& q, const std::string& id) {
  std::vector<uint64_t> seqs;
  while (auto next = q.NextReleased(id)) seqs.push_back(next->origin ? next->origin->seq : 0);
  return seqs;
}

TEST(PlanQueue, OnlyTheIdBeingPlannedIsHeld) {
  PlanQueue q;
  EXPECT_FALSE(q.Holds("a"));
  const uint64_t ticket = q.Start(Planning("a"));
  EXPECT_TRUE(q.Holds("a"));
  EXPECT_FALSE(q.Holds("b"));
  EXPECT_EQ(q.pending(), 1u);
  const auto done = q.Finish(ticket);
  ASSERT_TRUE(done);
  EXPECT_EQ(done->id, "a");
  EXPECT_FALSE(q.Holds("a"));
  EXPECT_EQ(q.pending(), 0u);
  EXPECT_FALSE(q.NextReleased("a"));  // nothing waited
}

TEST(PlanQueue, WaitingCommandsAreReleasedInArrivalOrderAfterTheirPlan) {
  PlanQueue q;
  const uint64_t ticket = q.Start(Planning("a"));
  for (uint64_t seq : {1u, 2u, 3u}) ASSERT_TRUE(q.Wait("a", Torque("a", seq)));
  EXPECT_FALSE(q.NextReleased("a"));  // not while the plan is in flight
  EXPECT_EQ(q.waiting("a"), 3u);
  ASSERT_TRUE(q.Finish(ticket));
  EXPECT_EQ(Released(q, "a"), (std::vector<uint64_t>{1, 2, 3}));
  EXPECT_EQ(q.waiting("a"), 0u);
}

TEST(PlanQueue, AtMostMaxWaitingCommandsWaitBehindOnePlan) {
  PlanQueue q;
  const uint64_t ticket = q.Start(Planning("a"));
  q.Start(Planning("b"));
  for (uint64_t seq = 1; seq <= PlanQueue::kMaxWaiting; ++seq)
    ASSERT_TRUE(q.Wait("a", Torque("a", seq))) << seq;
  EXPECT_FALSE(q.Wait("a", Torque("a", 9999)));  // refused, and not queued
  EXPECT_EQ(q.waiting("a"), PlanQueue::kMaxWaiting);
  EXPECT_TRUE(q.Wait("b", Torque("b", 1)));  // the bound is per plan
  ASSERT_TRUE(q.Finish(ticket));
  const std::vector<uint64_t> released = Released(q, "a");
  ASSERT_EQ(released.size(), PlanQueue::kMaxWaiting);
  EXPECT_EQ(released.front(), 1u);
  EXPECT_EQ(released.back(), PlanQueue::kMaxWaiting);
}

// A released command that starts a plan of its own holds the id again: the rest waits behind
// that plan, still in order, and later arrivals queue after it.
TEST(PlanQueue, ANewPlanFromAReleasedCommandHoldsTheRest) {
  PlanQueue q;
  const uint64_t first = q.Start(Planning("a"));
  for (uint64_t seq : {1u, 2u, 3u}) q.Wait("a", Torque("a", seq));
  ASSERT_TRUE(q.Finish(first));
  const auto next = q.NextReleased("a");
  ASSERT_TRUE(next);
  EXPECT_EQ(next->origin->seq, 1u);
  const uint64_t second = q.Start(Planning("a"));  // command 1 was a goal, say
  EXPECT_NE(second, first);
  EXPECT_TRUE(q.Holds("a"));
  EXPECT_FALSE(q.NextReleased("a"));
  EXPECT_TRUE(q.Wait("a", Torque("a", 4)));
  EXPECT_EQ(q.waiting("a"), 3u);
  ASSERT_TRUE(q.Finish(second));
  EXPECT_EQ(Released(q, "a"), (std::vector<uint64_t>{2, 3, 4}));
}

TEST(PlanQueue, ATicketThatIsNotOursChangesNothing) {
  PlanQueue q;
  const uint64_t ticket = q.Start(Planning("a"));
  q.Wait("a", Torque("a", 1));
  EXPECT_FALSE(q.Finish(ticket + 1));
  EXPECT_TRUE(q.Holds("a"));
  EXPECT_EQ(q.pending(), 1u);
  EXPECT_FALSE(q.NextReleased("a"));
  ASSERT_TRUE(q.Finish(ticket));
  EXPECT_FALSE(q.Finish(ticket));  // once only
  EXPECT_EQ(Released(q, "a"), std::vector<uint64_t>{1});
}

TEST(PlanQueue, SpawningCountsTheSpawnsInFlight) {
  PlanQueue q;
  using Kind = PlanQueue::Pending::Kind;
  const uint64_t s1 = q.Start(Planning("s1", Kind::kSpawn));
  q.Start(Planning("a", Kind::kGoal));
  q.Start(Planning("b", Kind::kParams));
  q.Start(Planning("s2", Kind::kSpawn));
  EXPECT_EQ(q.pending(), 4u);
  EXPECT_EQ(q.spawning(), 2u);
  q.Finish(s1);
  EXPECT_EQ(q.spawning(), 1u);
}

}  // namespace
}  // namespace sleigh::server
