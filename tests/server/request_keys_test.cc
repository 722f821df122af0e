// Idempotency keys (request_keys.h; issue 11, defect 8): the bookkeeping alone, then the World
// with the fake transport, a retry of a keyed spawn answered while and after its plan runs.
#include <gtest/gtest.h>

#include <deque>
#include <memory>

#include "fake_transport.h"
#include "manual_planner.h"
#include "sleigh/control/goal_grammar.h"
#include "sleigh/server/request_keys.h"
#include "sleigh/server/world.h"

namespace sleigh::server {
namespace {

RequestOrigin Keyed(const std::string& key, uint64_t seq, Op op = Op::kSpawn, uint8_t client = 1) {
  RequestOrigin o;
  o.client[0] = client;
  o.seq = seq;
  o.op = op;
  o.key = key;
  return o;
}

protocol::Reply Answer(const std::string& id) {
  protocol::Reply r;
  r.id = id;
  return r;
}

TEST(RequestKeys, AKeyIsExecutedOnceAndItsRetriesGetTheFirstAnswer) {
  RequestKeys keys;
  EXPECT_EQ(keys.Admit(Keyed("k", 1)).verdict, RequestKeys::Verdict::kNew);
  // Retries while it runs wait (another client's too: a key names the request, not the client).
  EXPECT_EQ(keys.Admit(Keyed("k", 2)).verdict, RequestKeys::Verdict::kInFlight);
  EXPECT_EQ(keys.Admit(Keyed("k", 7, Op::kSpawn, 2)).verdict, RequestKeys::Verdict::kInFlight);
  // Only the first request's answer counts; the waiters are handed back once.
  EXPECT_TRUE(keys.Answered(Keyed("k", 2), Answer("wrong")).empty());
  const auto waiting = keys.Answered(Keyed("k", 1), Answer("v1"));
  ASSERT_EQ(waiting.size(), 2u);
  EXPECT_EQ(waiting[0].seq, 2u);
  EXPECT_EQ(waiting[1].seq, 7u);
  EXPECT_TRUE(keys.Answered(Keyed("k", 1), Answer("again")).empty());
  const auto later = keys.Admit(Keyed("k", 3));
  EXPECT_EQ(later.verdict, RequestKeys::Verdict::kAnswered);
  ASSERT_TRUE(later.answer);
  EXPECT_EQ(later.answer->id, "v1");
}

TEST(RequestKeys, AnotherOpUnderAKeyIsAMismatchAndChangesNothing) {
  RequestKeys keys;
  keys.Admit(Keyed("k", 1, Op::kSpawn));
  const auto other = keys.Admit(Keyed("k", 2, Op::kKill));
  EXPECT_EQ(other.verdict, RequestKeys::Verdict::kMismatch);
  EXPECT_EQ(other.first_op, Op::kSpawn);
  EXPECT_TRUE(keys.Answered(Keyed("k", 2, Op::kKill), Answer("x")).empty());
  keys.Answered(Keyed("k", 1), Answer("v1"));
  EXPECT_EQ(keys.Admit(Keyed("k", 3)).answer->id, "v1");
}

TEST(RequestKeys, WaitersAndKeysAreBoundedAndTheOldestAnsweredKeyGoesFirst) {
  RequestKeys keys;
  keys.Admit(Keyed("busy", 1));
  for (size_t i = 0; i < RequestKeys::kMaxWaiting; ++i)
    EXPECT_EQ(keys.Admit(Keyed("busy", 10 + i)).verdict, RequestKeys::Verdict::kInFlight);
  EXPECT_EQ(keys.Admit(Keyed("busy", 99)).verdict, RequestKeys::Verdict::kCapacity);

  for (size_t i = 1; i < RequestKeys::kCapacity; ++i) {
    const std::string key = "k" + std::to_string(i);
    ASSERT_EQ(keys.Admit(Keyed(key, i)).verdict, RequestKeys::Verdict::kNew);
    keys.Answered(Keyed(key, i), Answer(key));
  }
  EXPECT_EQ(keys.size(), RequestKeys::kCapacity);
  // Full: a new key forgets the oldest answered one ("k1"), never the one in flight.
  EXPECT_EQ(keys.Admit(Keyed("new", 1)).verdict, RequestKeys::Verdict::kNew);
  EXPECT_EQ(keys.size(), RequestKeys::kCapacity);
  EXPECT_EQ(keys.Admit(Keyed("k1", 5)).verdict, RequestKeys::Verdict::kNew);  // forgotten
  EXPECT_EQ(keys.Admit(Keyed("k3", 5)).verdict, RequestKeys::Verdict::kAnswered);
  EXPECT_EQ(keys.Admit(Keyed("busy", 100)).verdict, RequestKeys::Verdict::kCapacity);  // kept
}

using testing::ManualPlanner;

// What ServerLoop::Dispatch does with a request: admit its key, then handle it.
void Dispatch(World& world, const FleetCommand& command, const RequestOrigin& origin) {
  if (world.AdmitKeyed(origin, 0.0)) world.Handle(command, origin, 0.0);
}

const protocol::Reply* ReplyTo(const testing::FakeTransport& t, uint64_t seq) {
  for (const auto& r : t.replies)
    if (r.origin.seq == seq) return &r.data;
  return nullptr;
}

TEST(RequestKeys, ARetriedSpawnIsSpawnedOnceAndEveryTryGetsItsId) {
  ServerConfig config;
  testing::FakeTransport transport;
  World world(config, transport);
  ManualPlanner planner;
  world.SetPlanner(&planner);
  InstanceSpec spec;
  spec.id = "v";
  spec.model = "viscous";
  spec.goal = control::ParseGoal("speed:v=0.3");  // planned: the reply waits for the plan
  const SpawnCommand spawn{spec};

  Dispatch(world, spawn, Keyed("spawn-v", 1));
  ASSERT_EQ(planner.jobs.size(), 1u);
  Dispatch(world, spawn, Keyed("spawn-v", 2));  // the client timed out meanwhile and retries
  EXPECT_EQ(planner.jobs.size(), 1u);           // not planned twice
  EXPECT_EQ(ReplyTo(transport, 1), nullptr);
  EXPECT_EQ(ReplyTo(transport, 2), nullptr);
  planner.FinishOne(world, 0.0);
  for (uint64_t seq : {1, 2}) {
    const protocol::Reply* r = ReplyTo(transport, seq);
    ASSERT_NE(r, nullptr) << seq;
    EXPECT_EQ(r->code, protocol::ErrorCode::kOk) << seq;
    EXPECT_EQ(r->id, "v") << seq;
  }
  Dispatch(world, spawn, Keyed("spawn-v", 3));  // and once more, after the answer
  ASSERT_NE(ReplyTo(transport, 3), nullptr);
  EXPECT_EQ(ReplyTo(transport, 3)->code, protocol::ErrorCode::kOk);
  EXPECT_EQ(ReplyTo(transport, 3)->id, "v");
  EXPECT_EQ(world.fleet().size(), 1u);

  // Without a key, the same spawn again is a second spawn: DUPLICATE_ID.
  Dispatch(world, spawn, Keyed("", 4));
  ASSERT_NE(ReplyTo(transport, 4), nullptr);
  EXPECT_EQ(ReplyTo(transport, 4)->code, protocol::ErrorCode::kDuplicateId);
  // The key under another op: BAD_REQUEST naming the key, and v is still there.
  Dispatch(world, KillCommand{"v"}, Keyed("spawn-v", 5, Op::kKill));
  ASSERT_NE(ReplyTo(transport, 5), nullptr);
  EXPECT_EQ(ReplyTo(transport, 5)->code, protocol::ErrorCode::kBadRequest);
  EXPECT_NE(ReplyTo(transport, 5)->message.find("spawn-v"), std::string::npos);
  EXPECT_EQ(world.fleet().size(), 1u);
}

}  // namespace
}  // namespace sleigh::server
