// The DDS adapter's translation of requests and samples into core commands (no DDS entities:
// plain samples).
#include <gtest/gtest.h>

#include <cstring>

#include "sleigh/server/dds/translate.h"

namespace sleigh::server::dds {
namespace {

// The InvalidCommand an envelope carries, or nullptr.
const InvalidCommand* InvalidOf(const Envelope& e) {
  const auto* notice = std::get_if<Notice>(&e.command);
  return notice == nullptr ? nullptr : std::get_if<InvalidCommand>(notice);
}

// A name given twice in a spawn's init is a BAD_REQUEST whose message says which list.
TEST(Translate, DuplicateNamesSayWhichList) {
  sleigh_NamedValue twice[2]{};
  std::strcpy(twice[0].name, "u");
  std::strcpy(twice[1].name, "u");
  sleigh_Request r{};
  r.seq = 3;
  r.body._d = sleigh_OP_SPAWN;
  std::strcpy(r.body._u.spawn.model, "viscous");
  r.body._u.spawn.init = {2, 2, twice, false};
  Envelope e = FromWire(r);
  ASSERT_TRUE(e.origin);
  EXPECT_EQ(e.origin->seq, 3u);
  const auto* invalid = InvalidOf(e);
  ASSERT_NE(invalid, nullptr);
  EXPECT_EQ(invalid->code, ErrorCode::kBadRequest);
  EXPECT_EQ(invalid->message, "init.u: given twice");

  r.body._u.spawn.init = {};
  r.body._u.spawn.params = {2, 2, twice, false};
  e = FromWire(r);
  ASSERT_NE(InvalidOf(e), nullptr);
  EXPECT_EQ(InvalidOf(e)->message, "params.u: given twice");

  r.body._d = sleigh_OP_SET_PARAMS;
  r.body._u.set_params = {};
  r.body._u.set_params.params = {2, 2, twice, false};
  e = FromWire(r);
  ASSERT_NE(InvalidOf(e), nullptr);
  EXPECT_EQ(InvalidOf(e)->message, "params.u: given twice");
}

// Every request lands in its kind: world control for the loop, everything else for the world's
// fleet handlers (nothing a valid request becomes is a notice). A torque request is held
// (source kRequest); a sample of sleigh/torque is streamed and carries the state it answers.
TEST(Translate, EveryRequestBecomesACommandOfItsKind) {
  for (int op = 1; op < static_cast<int>(protocol::kOpCount); ++op) {
    sleigh_Request r{};
    r.body._d = static_cast<decltype(r.body._d)>(op);
    const Envelope e = FromWire(r);
    const bool control = op == sleigh_OP_PAUSE || op == sleigh_OP_RESUME || op == sleigh_OP_STEP ||
                         op == sleigh_OP_SET_RATE;
    EXPECT_EQ(std::holds_alternative<WorldControl>(e.command), control) << op;
    EXPECT_EQ(std::holds_alternative<FleetCommand>(e.command), !control) << op;
    ASSERT_TRUE(e.origin) << op;
    EXPECT_EQ(static_cast<int>(e.origin->op), op);
  }
  // A request that ends before its body (a zeroed one reads as such): BAD_REQUEST, op none.
  {
    const Envelope none = FromWire(sleigh_Request{});
    ASSERT_NE(InvalidOf(none), nullptr);
    EXPECT_EQ(InvalidOf(none)->code, protocol::ErrorCode::kBadRequest);
    EXPECT_NE(InvalidOf(none)->message.find("no body"), std::string::npos)
        << InvalidOf(none)->message;
    ASSERT_TRUE(none.origin);
    EXPECT_EQ(none.origin->op, protocol::Op::kNone);
  }
  sleigh_Request r{};
  r.body._d = sleigh_OP_TORQUE;
  std::strcpy(r.body._u.torque.id, "v1");
  r.body._u.torque.tau = 0.25;
  const Envelope request = FromWire(r);
  const auto* held = std::get_if<TorqueCommand>(&std::get<FleetCommand>(request.command));
  ASSERT_NE(held, nullptr);
  EXPECT_EQ(held->id, "v1");
  EXPECT_EQ(held->tau, 0.25);
  EXPECT_EQ(held->source, TorqueSource::kRequest);

  sleigh_TorqueCommand sample{};
  std::strcpy(sample.id, "v1");
  sample.tau = -0.5;
  sample.answers = 42;
  const Envelope streamed = FromWire(sample);
  EXPECT_FALSE(streamed.origin);
  const auto* topic = std::get_if<TorqueCommand>(&std::get<FleetCommand>(streamed.command));
  ASSERT_NE(topic, nullptr);
  EXPECT_EQ(topic->tau, -0.5);
  EXPECT_EQ(topic->source, TorqueSource::kTopic);
  EXPECT_EQ(topic->answers, 42u);
}

}  // namespace
}  // namespace sleigh::server::dds
