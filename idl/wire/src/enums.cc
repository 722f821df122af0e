// The one place that holds the codes of sleigh/protocol/codes.h equal to the IDL's enumerators:
// the translators convert between them with static_cast, which is right only because of these.
// A new enumerator appended on one side and not the other fails here.
#include "sleigh.h"
#include "sleigh/protocol/codes.h"

namespace sleigh::wire {
namespace {

using namespace protocol;

template <class A, class B>
constexpr bool Same(A a, B b) {
  return static_cast<int>(a) == static_cast<int>(b);
}

static_assert(Same(ErrorCode::kOk, sleigh_ERR_OK));
static_assert(Same(ErrorCode::kUnknownInstance, sleigh_ERR_UNKNOWN_INSTANCE));
static_assert(Same(ErrorCode::kDuplicateId, sleigh_ERR_DUPLICATE_ID));
static_assert(Same(ErrorCode::kUnknownModel, sleigh_ERR_UNKNOWN_MODEL));
static_assert(Same(ErrorCode::kInvalidParameter, sleigh_ERR_INVALID_PARAMETER));
static_assert(Same(ErrorCode::kInvalidState, sleigh_ERR_INVALID_STATE));
static_assert(Same(ErrorCode::kInvalidTorque, sleigh_ERR_INVALID_TORQUE));
static_assert(Same(ErrorCode::kTorqueLimit, sleigh_ERR_TORQUE_LIMIT));
static_assert(Same(ErrorCode::kInvalidGoal, sleigh_ERR_INVALID_GOAL));
static_assert(Same(ErrorCode::kNotActuated, sleigh_ERR_NOT_ACTUATED));
static_assert(Same(ErrorCode::kBadRequest, sleigh_ERR_BAD_REQUEST));
static_assert(Same(ErrorCode::kFaulted, sleigh_ERR_FAULTED));
static_assert(Same(ErrorCode::kTimeout, sleigh_ERR_TIMEOUT));
static_assert(Same(ErrorCode::kCapacity, sleigh_ERR_CAPACITY));
static_assert(Same(ErrorCode::kInternal, sleigh_ERR_INTERNAL));
static_assert(kErrorCodeCount == sleigh_ERR_INTERNAL + 1);

static_assert(Same(ControlMode::kNone, sleigh_MODE_NONE));
static_assert(Same(ControlMode::kExternal, sleigh_MODE_EXTERNAL));
static_assert(Same(ControlMode::kPeriodic, sleigh_MODE_PERIODIC));
static_assert(Same(ControlMode::kSpeedHeading, sleigh_MODE_SPEED_HEADING));
static_assert(Same(ControlMode::kPath, sleigh_MODE_PATH));
static_assert(Same(ControlMode::kWell, sleigh_MODE_WELL));
static_assert(kControlModeCount == sleigh_MODE_WELL + 1);

static_assert(Same(InstanceStatus::kRunning, sleigh_STATUS_RUNNING));
static_assert(Same(InstanceStatus::kFault, sleigh_STATUS_FAULT));

static_assert(Same(Severity::kInfo, sleigh_SEV_INFO));
static_assert(Same(Severity::kWarning, sleigh_SEV_WARNING));
static_assert(Same(Severity::kError, sleigh_SEV_ERROR));

static_assert(Same(EventKind::kServerStarted, sleigh_EV_SERVER_STARTED));
static_assert(Same(EventKind::kServerStopping, sleigh_EV_SERVER_STOPPING));
static_assert(Same(EventKind::kSpawned, sleigh_EV_SPAWNED));
static_assert(Same(EventKind::kKilled, sleigh_EV_KILLED));
static_assert(Same(EventKind::kReset, sleigh_EV_RESET));
static_assert(Same(EventKind::kParamsChanged, sleigh_EV_PARAMS_CHANGED));
static_assert(Same(EventKind::kGoalSet, sleigh_EV_GOAL_SET));
static_assert(Same(EventKind::kGoalCancelled, sleigh_EV_GOAL_CANCELLED));
static_assert(Same(EventKind::kCommandRejected, sleigh_EV_COMMAND_REJECTED));
static_assert(Same(EventKind::kTorqueWriterLost, sleigh_EV_TORQUE_WRITER_LOST));
static_assert(Same(EventKind::kCommandTimeout, sleigh_EV_COMMAND_TIMEOUT));
static_assert(Same(EventKind::kFault, sleigh_EV_FAULT));
static_assert(Same(EventKind::kWorldChanged, sleigh_EV_WORLD_CHANGED));
static_assert(Same(EventKind::kTorqueSaturated, sleigh_EV_TORQUE_SATURATED));
static_assert(Same(EventKind::kControllerRegistered, sleigh_EV_CONTROLLER_REGISTERED));
static_assert(Same(EventKind::kControllerUnregistered, sleigh_EV_CONTROLLER_UNREGISTERED));
static_assert(Same(EventKind::kControllerDropped, sleigh_EV_CONTROLLER_DROPPED));
static_assert(kEventKindCount == sleigh_EV_CONTROLLER_DROPPED + 1);

static_assert(Same(TimeMode::kKeep, sleigh_TIME_KEEP));
static_assert(Same(TimeMode::kRealtime, sleigh_TIME_REALTIME));
static_assert(Same(TimeMode::kAsFastAsPossible, sleigh_TIME_AS_FAST_AS_POSSIBLE));
static_assert(Same(TimeMode::kLockstep, sleigh_TIME_LOCKSTEP));
static_assert(Same(TimeMode::kSynchronous, sleigh_TIME_SYNCHRONOUS));
static_assert(kTimeModeCount == sleigh_TIME_SYNCHRONOUS + 1);

static_assert(Same(Op::kNone, sleigh_OP_NONE));
static_assert(Same(Op::kSpawn, sleigh_OP_SPAWN));
static_assert(Same(Op::kKill, sleigh_OP_KILL));
static_assert(Same(Op::kReset, sleigh_OP_RESET));
static_assert(Same(Op::kSetParams, sleigh_OP_SET_PARAMS));
static_assert(Same(Op::kPause, sleigh_OP_PAUSE));
static_assert(Same(Op::kResume, sleigh_OP_RESUME));
static_assert(Same(Op::kStep, sleigh_OP_STEP));
static_assert(Same(Op::kSetRate, sleigh_OP_SET_RATE));
static_assert(Same(Op::kList, sleigh_OP_LIST));
static_assert(Same(Op::kTorque, sleigh_OP_TORQUE));
static_assert(Same(Op::kSetGoal, sleigh_OP_SET_GOAL));
static_assert(Same(Op::kRegisterController, sleigh_OP_REGISTER_CONTROLLER));
static_assert(Same(Op::kUnregisterController, sleigh_OP_UNREGISTER_CONTROLLER));
static_assert(kOpCount == sleigh_OP_UNREGISTER_CONTROLLER + 1);

}  // namespace
}  // namespace sleigh::wire
