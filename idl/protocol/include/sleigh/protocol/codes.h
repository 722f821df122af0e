// The codes of the wire contract as plain C++ (no DDS): error codes of replies and events,
// control modes, instance status, event kinds, request ops and time modes. Shared by the server
// core and the client library; the numeric values equal the enumerators of idl/sleigh.idl (one
// place checks it: idl/wire/enums.cc), and the names are what sleighctl prints.
#pragma once

#include "sleigh/control/goal.h"

namespace sleigh::protocol {

enum class ErrorCode : int {
  kOk = 0,
  kUnknownInstance,
  kDuplicateId,
  kUnknownModel,
  kInvalidParameter,
  kInvalidState,
  kInvalidTorque,
  kTorqueLimit,
  kInvalidGoal,
  kNotActuated,
  kBadRequest,
  kFaulted,
  kTimeout,
  kCapacity,
  kInternal,
};
inline constexpr int kErrorCodeCount = static_cast<int>(ErrorCode::kInternal) + 1;

inline const char* ToString(ErrorCode code) {
  static const char* const kNames[] = {"OK",
                                       "UNKNOWN_INSTANCE",
                                       "DUPLICATE_ID",
                                       "UNKNOWN_MODEL",
                                       "INVALID_PARAMETER",
                                       "INVALID_STATE",
                                       "INVALID_TORQUE",
                                       "TORQUE_LIMIT",
                                       "INVALID_GOAL",
                                       "NOT_ACTUATED",
                                       "BAD_REQUEST",
                                       "FAULTED",
                                       "TIMEOUT",
                                       "CAPACITY",
                                       "INTERNAL"};
  const int i = static_cast<int>(code);
  return i >= 0 && i < kErrorCodeCount ? kNames[i] : "INTERNAL";
}

// Per-instance control mode: none, external, then one mode per server-side goal kind in the
// order of control::kGoalKinds (goal.h), so the names and ModeOf derive from that table.
enum class ControlMode : int { kNone = 0, kExternal, kPeriodic, kSpeedHeading, kPath, kWell };
inline constexpr int kControlModeCount = static_cast<int>(ControlMode::kWell) + 1;

// The mode a goal puts an instance in (NoGoal: none).
inline ControlMode ModeOf(const control::Goal& goal) {
  return goal.index() == 0 ? ControlMode::kNone : static_cast<ControlMode>(goal.index() + 1);
}
static_assert(static_cast<int>(ControlMode::kPeriodic) ==
              control::GoalIndex<control::PeriodicGoal>() + 1);
static_assert(static_cast<int>(ControlMode::kSpeedHeading) ==
              control::GoalIndex<control::SpeedHeadingGoal>() + 1);
static_assert(static_cast<int>(ControlMode::kPath) == control::GoalIndex<control::PathGoal>() + 1);
static_assert(static_cast<int>(ControlMode::kWell) == control::GoalIndex<control::WellGoal>() + 1);
static_assert(kControlModeCount == std::variant_size_v<control::Goal> + 1,
              "a mode per goal kind, and external");

inline const char* ToString(ControlMode mode) {
  const int i = static_cast<int>(mode);
  if (i == static_cast<int>(ControlMode::kExternal)) return "external";
  if (i <= 0 || i >= kControlModeCount) return control::kGoalKinds[0].name;
  return control::kGoalKinds[i - 1].name;
}

enum class InstanceStatus : int { kRunning = 0, kFault };
inline const char* ToString(InstanceStatus status) {
  return status == InstanceStatus::kFault ? "fault" : "running";
}

enum class Severity : int { kInfo = 0, kWarning, kError };
inline const char* ToString(Severity s) {
  return s == Severity::kError ? "error" : s == Severity::kWarning ? "warning" : "info";
}

enum class EventKind : int {
  kServerStarted = 0,
  kServerStopping,
  kSpawned,
  kKilled,
  kReset,
  kParamsChanged,
  kGoalSet,
  kGoalCancelled,
  kCommandRejected,
  kTorqueWriterLost,
  kCommandTimeout,
  kFault,
  kWorldChanged,
  kTorqueSaturated,         // a server-side controller's torque was clipped to the limit (once per
                            // controller)
  kControllerRegistered,    // a lockstep controller joined the barrier
  kControllerUnregistered,  // it left on request, or its instance went away
  kControllerDropped,       // liveliness lapsed or no answer within the lockstep timeout
};
inline constexpr int kEventKindCount = static_cast<int>(EventKind::kControllerDropped) + 1;
inline const char* ToString(EventKind kind) {
  static const char* const kNames[] = {"server_started",
                                       "server_stopping",
                                       "spawned",
                                       "killed",
                                       "reset",
                                       "params_changed",
                                       "goal_set",
                                       "goal_cancelled",
                                       "command_rejected",
                                       "torque_writer_lost",
                                       "command_timeout",
                                       "fault",
                                       "world_changed",
                                       "torque_saturated",
                                       "controller_registered",
                                       "controller_unregistered",
                                       "controller_dropped"};
  static_assert(sizeof(kNames) / sizeof(kNames[0]) == kEventKindCount);
  const int i = static_cast<int>(kind);
  return i >= 0 && i < kEventKindCount ? kNames[i] : "unknown";
}

// How the world's time advances. kLockstep: only step requests tick; kSynchronous: a tick runs as
// soon as every registered controller has answered. Both wait for the registered controllers.
enum class TimeMode : int { kKeep = 0, kRealtime, kAsFastAsPossible, kLockstep, kSynchronous };
inline constexpr int kTimeModeCount = static_cast<int>(TimeMode::kSynchronous) + 1;
inline const char* ToString(TimeMode mode) {
  static const char* const kNames[] = {"keep", "realtime", "as_fast_as_possible", "lockstep",
                                       "synchronous"};
  const int i = static_cast<int>(mode);
  return i >= 0 && i < kTimeModeCount ? kNames[i] : "keep";
}

// The request kinds, in the order of the IDL's Op; kNone (a request without a body, refused)
// aside, in the order of protocol::Request (requests.h).
enum class Op : int {
  kNone = 0,
  kSpawn,
  kKill,
  kReset,
  kSetParams,
  kPause,
  kResume,
  kStep,
  kSetRate,
  kList,
  kTorque,
  kSetGoal,
  kRegisterController,
  kUnregisterController,
};
inline constexpr int kOpCount = static_cast<int>(Op::kUnregisterController) + 1;
inline const char* ToString(Op op) {
  static const char* const names[] = {"none",
                                      "spawn",
                                      "kill",
                                      "reset",
                                      "set_params",
                                      "pause",
                                      "resume",
                                      "step",
                                      "rate",
                                      "list",
                                      "torque",
                                      "goal",
                                      "register_controller",
                                      "unregister_controller"};
  static_assert(sizeof(names) / sizeof(names[0]) == kOpCount, "one name per Op");
  const int i = static_cast<int>(op);
  return i >= 0 && i < kOpCount ? names[i] : "unknown";
}

}  // namespace sleigh::protocol
