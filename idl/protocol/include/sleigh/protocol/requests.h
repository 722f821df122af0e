// What clients ask of a server, as owned C++ types: the requests of sleigh/request (one struct
// per Op, in a variant whose alternatives follow the Op order), the streamed commands of
// sleigh/torque and sleigh/goal, and the reply. The client library builds these, the wire
// translates them (sleigh/wire/translate.h), the server core executes them. No DDS here.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <type_traits>
#include <variant>
#include <vector>

#include "sleigh/control/goal.h"
#include "sleigh/models/params.h"
#include "sleigh/protocol/codes.h"

namespace sleigh::protocol {

// What to spawn. Unset optionals take the server's defaults.
struct SpawnSpec {
  std::string id;                         // empty: the server picks "<model>-<n>"
  std::string model;                      // catalogue id
  models::ParamMap params;                // model parameters by name (sleigh-analyze models)
  models::ParamMap init;                  // initial-state entries by name
  std::optional<double> torque_limit;     // [N m] > 0: external commands above it are rejected
  std::optional<double> command_timeout;  // [s] >= 0, 0 = off
  std::optional<double> rtol;             // CVODE relative tolerance
  std::optional<double> atol;             // CVODE absolute tolerance
  control::Goal goal;                     // NoGoal: no server-side controller
};

struct SpawnRequest {
  SpawnSpec spec;
};
struct KillRequest {
  std::string id;
};
struct ResetRequest {
  std::string id;
  models::ParamMap init;  // entries override the model's default initial state
};
struct SetParamsRequest {
  std::string id;
  models::ParamMap params;  // merged into the current parameters
};
struct PauseRequest {};
struct ResumeRequest {};
struct StepRequest {
  uint64_t ticks = 1;
};  // paused, lockstep or synchronous world only
// 0 (kKeep) keeps the current value.
struct SetRateRequest {
  double rate_hz = 0.0;  // [1/s] wall tick rate
  double rtf = 0.0;      // real-time factor
  TimeMode mode = TimeMode::kKeep;
};
struct ListRequest {};
struct TorqueRequest {  // held until changed (zero-order hold), no liveliness
  std::string id;
  double tau = 0.0;  // [N m]
};
// Also the sample of sleigh/goal (fire and forget: errors only as events).
struct GoalRequest {
  std::string id;
  control::Goal goal;
};
// Lockstep: the world's ticks wait for this instance's controller.
struct RegisterControllerRequest {
  std::string id;
};
struct UnregisterControllerRequest {
  std::string id;
};

// Alternative i is the request of Op i + 1 (Op::kNone, a request without a body, has none).
using Request =
    std::variant<SpawnRequest, KillRequest, ResetRequest, SetParamsRequest, PauseRequest,
                 ResumeRequest, StepRequest, SetRateRequest, ListRequest, TorqueRequest,
                 GoalRequest, RegisterControllerRequest, UnregisterControllerRequest>;
inline constexpr size_t AlternativeOf(Op op) { return static_cast<size_t>(op) - 1; }
static_assert(std::variant_size_v<Request> + 1 == kOpCount, "one request type per Op but kNone");
static_assert(
    std::is_same_v<std::variant_alternative_t<AlternativeOf(Op::kSpawn), Request>, SpawnRequest>);
static_assert(
    std::is_same_v<std::variant_alternative_t<AlternativeOf(Op::kSetGoal), Request>, GoalRequest>);
static_assert(
    std::is_same_v<std::variant_alternative_t<AlternativeOf(Op::kList), Request>, ListRequest>);
static_assert(
    std::is_same_v<std::variant_alternative_t<AlternativeOf(Op::kUnregisterController), Request>,
                   UnregisterControllerRequest>);
inline Op OpOf(const Request& request) { return static_cast<Op>(request.index() + 1); }

// A sample of sleigh/torque: a streamed low-level command (its writer's liveliness is a
// fail-safe: the server zeroes the torque when it lapses).
struct TorqueSample {
  std::string id;
  double tau = 0.0;      // [N m]
  uint64_t seq = 0;      // the writer's own counter
  uint64_t answers = 0;  // State.seq this command answers (0 = none); lockstep counts it
};

// The answer to one request. A client is told apart by its request writer (wire addressing,
// not part of this type).
struct Reply {
  std::string server;  // who answered
  Op op = Op::kList;   // what was asked
  ErrorCode code = ErrorCode::kOk;
  std::string message;           // empty on success; "field: why" otherwise
  std::string id;                // spawn: the id given to the new instance
  std::vector<std::string> ids;  // list: the fleet in server order
  uint64_t tick = 0;             // server tick when the reply was made
  double sim_time = 0.0;         // [s]
  bool ok() const { return code == ErrorCode::kOk; }
};

}  // namespace sleigh::protocol
