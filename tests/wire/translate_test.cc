// Every published protocol type survives ToWire -> FromWire unchanged, field by field (the field
// lists come from VisitFields, so a field that a translator forgets fails here), and requests
// and replies survive the trip through the IDL union.
#include <gtest/gtest.h>

#include <cstring>
#include <sstream>

#include "sleigh/protocol/overloaded.h"
#include "sleigh/wire/translate.h"

namespace sleigh::wire {
namespace {

// Sets every field to a value of its own (n counts the fields).
struct Filler {
  int n = 0;
  void operator()(const char*, std::string& v) { v = "f" + std::to_string(++n); }
  void operator()(const char*, double& v) { v = ++n + 0.25; }
  void operator()(const char*, bool& v) { v = (++n % 2) == 1; }
  void operator()(const char*, uint32_t& v) { v = static_cast<uint32_t>(++n); }
  void operator()(const char*, uint64_t& v) { v = static_cast<uint64_t>(++n) << 33; }
  template <class Code, class = decltype(protocol::ToString(Code{}))>
  void operator()(const char*, Code& v) {
    v = static_cast<Code>(1 + (++n % 2));  // 1 or 2: valid for every code
  }
  void operator()(const char*, std::vector<std::string>& v) {
    v = {"a" + std::to_string(++n), "b"};
  }
  void operator()(const char*, std::vector<double>& v) { v = {++n + 0.5, -1.0, 2.0, 3.0, 4.0}; }
  void operator()(const char*, models::ParamMap& v) {
    v = {{"k" + std::to_string(++n), 1.5}, {"z", -2.0}};
  }
  void operator()(const char*, std::vector<std::pair<std::string, double>>& v) {
    v = {{"p" + std::to_string(++n), 0.5}};
  }
  void operator()(const char*, control::Goal& v) {
    control::PathGoal goal;
    goal.path = control::WaypointPath{{{++n + 0.5, -1.0}, {3.0, 4.0}}};
    goal.speed = 0.3;
    v = goal;
  }
};

// A goal as text: its kind, and a waypoint path's points and speed (goal_wire_test.cc checks
// every kind's fields; here the catalogue's goal must survive the trip at all).
std::string GoalText(const control::Goal& goal) {
  std::ostringstream out;
  out << control::GoalKind(goal);
  if (const auto* p = std::get_if<control::PathGoal>(&goal)) {
    out << " v=" << p->speed;
    if (const auto* w = std::get_if<control::WaypointPath>(&p->path))
      for (const auto& point : w->points) out << " " << point[0] << "," << point[1];
  }
  return out.str();
}

// Every field as text, in order.
struct Printer {
  std::ostringstream out;
  template <class V>
  void operator()(const char* name, const V& v) {
    out << name << "=";
    if constexpr (std::is_enum_v<V>)
      out << static_cast<int>(v);
    else if constexpr (std::is_same_v<V, control::Goal>)
      out << GoalText(v);
    else if constexpr (std::is_same_v<V, models::ParamMap> ||
                       std::is_same_v<V, std::vector<std::pair<std::string, double>>>)
      for (const auto& [k, x] : v) out << k << ":" << x << ",";
    else if constexpr (std::is_same_v<V, std::vector<std::string>> ||
                       std::is_same_v<V, std::vector<double>>)
      for (const auto& x : v) out << x << ",";
    else
      out << v;
    out << ";";
  }
};

template <class T>
std::string Fields(const T& value) {
  Printer p;
  T::VisitFields(value, p);
  return p.out.str();
}

template <class T>
T Filled() {
  T value;
  Filler f;
  T::VisitFields(value, f);
  return value;
}

template <class T>
class PublishedTypes : public ::testing::Test {};
using Types = ::testing::Types<protocol::State, protocol::InstanceInfo, protocol::Event,
                               protocol::Clock, protocol::ControllerReport, protocol::ServerInfo>;
TYPED_TEST_SUITE(PublishedTypes, Types);

TYPED_TEST(PublishedTypes, RoundTripKeepsEveryField) {
  TypeParam in = Filled<TypeParam>();
  if constexpr (std::is_same_v<TypeParam, protocol::State>)
    in.nq = 4;  // pose + one shape coordinate
  WireBuffer<TypeParam> buffer;
  ToWire(in, &buffer);
  const TypeParam out = FromWire(buffer.sample);
  EXPECT_EQ(Fields(out), Fields(in));
  EXPECT_NE(Fields(in), Fields(TypeParam{}));  // the filler reached every field that matters
}

TEST(Translate, EveryRequestKindRoundTrips) {
  protocol::SpawnSpec spec;
  spec.id = "v1";
  spec.model = "viscous";
  spec.params = {{"c", 1.0}};
  spec.init = {{"u", 0.1}};
  spec.torque_limit = 5.0;
  spec.goal = control::PeriodicGoal{{2.0, 1.0, 0.0, 0.0, control::Wave::kSin}};
  const std::vector<protocol::Request> requests = {
      protocol::SpawnRequest{spec},
      protocol::KillRequest{"a"},
      protocol::ResetRequest{"a", {{"u", 0.2}}},
      protocol::SetParamsRequest{"a", {{"m", 2.0}}},
      protocol::PauseRequest{},
      protocol::ResumeRequest{},
      protocol::StepRequest{7},
      protocol::SetRateRequest{50.0, 2.0, protocol::TimeMode::kLockstep},
      protocol::ListRequest{},
      protocol::TorqueRequest{"a", 0.5},
      protocol::GoalRequest{"a", control::NoGoal{}},
      protocol::RegisterControllerRequest{"a"},
      protocol::UnregisterControllerRequest{"b"},
  };
  ASSERT_EQ(requests.size() + 1, static_cast<size_t>(protocol::kOpCount));  // + kNone
  EXPECT_EQ(protocol::OpOf(requests.front()), protocol::Op::kSpawn);
  for (const auto& request : requests) {
    RequestBuffer buffer;
    ToWire(request, &buffer);
    const protocol::Request back = FromWire(buffer.body);
    ASSERT_EQ(back.index(), request.index());
    std::visit(protocol::Overloaded{
                   [&](const protocol::SpawnRequest& r) {
                     EXPECT_EQ(r.spec.id, "v1");
                     EXPECT_EQ(r.spec.model, "viscous");
                     EXPECT_EQ(r.spec.params, spec.params);
                     EXPECT_EQ(r.spec.init, spec.init);
                     EXPECT_EQ(r.spec.torque_limit, 5.0);
                     EXPECT_FALSE(r.spec.command_timeout);  // unset stays unset (NaN on the wire)
                     EXPECT_TRUE(std::holds_alternative<control::PeriodicGoal>(r.spec.goal));
                   },
                   [&](const protocol::KillRequest& r) { EXPECT_EQ(r.id, "a"); },
                   [&](const protocol::ResetRequest& r) { EXPECT_EQ(r.init.at("u"), 0.2); },
                   [&](const protocol::SetParamsRequest& r) { EXPECT_EQ(r.params.at("m"), 2.0); },
                   [&](const protocol::PauseRequest&) {},
                   [&](const protocol::ResumeRequest&) {},
                   [&](const protocol::StepRequest& r) { EXPECT_EQ(r.ticks, 7u); },
                   [&](const protocol::SetRateRequest& r) {
                     EXPECT_EQ(r.rate_hz, 50.0);
                     EXPECT_EQ(r.rtf, 2.0);
                     EXPECT_EQ(r.mode, protocol::TimeMode::kLockstep);
                   },
                   [&](const protocol::ListRequest&) {},
                   [&](const protocol::TorqueRequest& r) { EXPECT_EQ(r.tau, 0.5); },
                   [&](const protocol::GoalRequest& r) {
                     EXPECT_TRUE(std::holds_alternative<control::NoGoal>(r.goal));
                   },
                   [&](const protocol::RegisterControllerRequest& r) { EXPECT_EQ(r.id, "a"); },
                   [&](const protocol::UnregisterControllerRequest& r) { EXPECT_EQ(r.id, "b"); },
               },
               back);
  }
}

// Op none (what a sample without its body decodes to) and path kind none are refused, naming why.
TEST(Translate, NoBodyAndNoPathShapeAreInvalidArguments) {
  try {
    FromWire(sleigh_RequestBody{});
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("no body"), std::string::npos) << e.what();
  }
  sleigh_GoalSpec goal{};
  goal._d = sleigh_GOAL_PATH;  // its shape left zero: PATH_NONE
  try {
    FromWire(goal);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("goal.path: no shape"), std::string::npos) << e.what();
  }
}

// Fuzz finding 4: libddsc 0.10.2 delivered a PathSpec.at_end of 2587877376 from a forged sample.
// Every enum of a received sample is read as its integer (wire::RawEnum): an out-of-range value
// reads as the member's default (stop, sin, proportional), an unknown time mode is refused.
TEST(Translate, OutOfRangeEnumeratorsReadAsTheirDefault) {
  const uint32_t garbage = 2587877376u;
  sleigh_GoalSpec path{};
  path._d = sleigh_GOAL_PATH;
  path._u.path.shape._d = sleigh_PATH_LINE;
  path._u.path.speed = 0.2;
  std::memcpy(&path._u.path.at_end, &garbage, sizeof garbage);
  EXPECT_EQ(std::get<control::PathGoal>(FromWire(path)).end, control::PathEnd::kStop);
  sleigh_GoalSpec periodic{};
  periodic._d = sleigh_GOAL_PERIODIC;
  std::memcpy(&periodic._u.periodic.wave, &garbage, sizeof garbage);
  EXPECT_EQ(std::get<control::PeriodicGoal>(FromWire(periodic)).torque.wave, control::Wave::kSin);
  sleigh_GoalSpec speed{};
  speed._d = sleigh_GOAL_SPEED_HEADING;
  std::memcpy(&speed._u.speed_heading.law, &garbage, sizeof garbage);
  EXPECT_EQ(std::get<control::SpeedHeadingGoal>(FromWire(speed)).law,
            control::HeadingLaw::kProportional);
  sleigh_RequestBody rate{};
  rate._d = sleigh_OP_SET_RATE;
  std::memcpy(&rate._u.rate.mode, &garbage, sizeof garbage);
  EXPECT_THROW(FromWire(rate), std::invalid_argument);
}

TEST(Translate, AnUnknownOpIsAnInvalidArgumentNamingIt) {
  sleigh_RequestBody body{};
  body._d = static_cast<sleigh_Op>(99);
  try {
    FromWire(body);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "unknown op 99");
  }
}

TEST(Translate, ReplyRoundTrips) {
  protocol::Reply in;
  in.server = "lab";
  in.op = protocol::Op::kList;
  in.code = protocol::ErrorCode::kCapacity;
  in.message = "full";
  in.id = "x";
  in.ids = {"a", "b", "c"};
  in.tick = 12;
  in.sim_time = 0.12;
  ReplyBuffer buffer;
  ToWire(in, &buffer);
  const protocol::Reply out = FromWire(buffer.sample);
  EXPECT_EQ(out.server, "lab");
  EXPECT_EQ(out.op, protocol::Op::kList);
  EXPECT_EQ(out.code, protocol::ErrorCode::kCapacity);
  EXPECT_EQ(out.message, "full");
  EXPECT_EQ(out.id, "x");
  EXPECT_EQ(out.ids, in.ids);
  EXPECT_EQ(out.tick, 12u);
  EXPECT_EQ(out.sim_time, 0.12);
}

}  // namespace
}  // namespace sleigh::wire
