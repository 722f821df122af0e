// sleigh/request, sleigh/torque, sleigh/goal, sleigh/reply.
#include <cmath>
#include <limits>
#include <stdexcept>

#include "sequences.h"
#include "sleigh/protocol/overloaded.h"

namespace sleigh::wire {
namespace {

using namespace protocol;

constexpr double kDefault = std::numeric_limits<double>::quiet_NaN();  // "the server's default"
double OrDefault(const std::optional<double>& v) { return v.value_or(kDefault); }
std::optional<double> Optional(double v) {
  return std::isnan(v) ? std::nullopt : std::optional<double>(v);
}

SpawnSpec FromWire(const sleigh_SpawnArgs& a) {
  SpawnSpec spec;
  spec.id = a.id;
  spec.model = a.model;
  spec.params = wire::FromWire(a.params, "params");
  spec.init = wire::FromWire(a.init, "init");
  spec.torque_limit = Optional(a.torque_limit);
  spec.command_timeout = Optional(a.command_timeout);
  spec.rtol = Optional(a.rtol);
  spec.atol = Optional(a.atol);
  spec.goal = wire::FromWire(a.goal);
  return spec;
}

}  // namespace

void ToWire(const Request& in, RequestBuffer* out) {
  sleigh_RequestBody& b = out->body;
  b = sleigh_RequestBody{};
  b._d = static_cast<sleigh_Op>(OpOf(in));
  std::visit(
      Overloaded{
          [&](const SpawnRequest& r) {
            auto& a = b._u.spawn;
            CopyBounded(a.id, r.spec.id);
            CopyBounded(a.model, r.spec.model);
            a.params = detail::ValuesView(r.spec.params, &out->params);
            a.init = detail::ValuesView(r.spec.init, &out->init);
            a.torque_limit = OrDefault(r.spec.torque_limit);
            a.command_timeout = OrDefault(r.spec.command_timeout);
            a.rtol = OrDefault(r.spec.rtol);
            a.atol = OrDefault(r.spec.atol);
            wire::ToWire(r.spec.goal, &out->goal);
            a.goal = out->goal.spec;
          },
          [&](const KillRequest& r) { CopyBounded(b._u.kill, r.id); },
          [&](const ResetRequest& r) {
            CopyBounded(b._u.reset.id, r.id);
            b._u.reset.init = detail::ValuesView(r.init, &out->init);
          },
          [&](const SetParamsRequest& r) {
            CopyBounded(b._u.set_params.id, r.id);
            b._u.set_params.params = detail::ValuesView(r.params, &out->params);
          },
          [&](const PauseRequest&) {},
          [&](const ResumeRequest&) {},
          [&](const StepRequest& r) {
            if (r.ticks > std::numeric_limits<uint32_t>::max())
              throw std::invalid_argument("step: at most 4294967295 ticks");
            b._u.step = static_cast<uint32_t>(r.ticks);
          },
          [&](const SetRateRequest& r) {
            b._u.rate.rate_hz = r.rate_hz;
            b._u.rate.rtf = r.rtf;
            b._u.rate.mode = static_cast<sleigh_TimeMode>(r.mode);
          },
          [&](const ListRequest&) {},
          [&](const TorqueRequest& r) {
            CopyBounded(b._u.torque.id, r.id);
            b._u.torque.tau = r.tau;
          },
          [&](const GoalRequest& r) {
            CopyBounded(b._u.goal.id, r.id);
            wire::ToWire(r.goal, &out->goal);
            b._u.goal.goal = out->goal.spec;
          },
          [&](const RegisterControllerRequest& r) { CopyBounded(b._u.register_controller, r.id); },
          [&](const UnregisterControllerRequest& r) {
            CopyBounded(b._u.unregister_controller, r.id);
          },
      },
      in);
}

Request FromWire(const sleigh_RequestBody& b) {
  switch (RawEnum(b._d)) {
    case sleigh_OP_NONE:
      throw std::invalid_argument(
          "request: no body (op none): the sample ends before it, as a client built from an older "
          "IDL sends it; update the client");
    case sleigh_OP_SPAWN:
      return SpawnRequest{FromWire(b._u.spawn)};
    case sleigh_OP_KILL:
      return KillRequest{b._u.kill};
    case sleigh_OP_RESET:
      return ResetRequest{b._u.reset.id, wire::FromWire(b._u.reset.init, "init")};
    case sleigh_OP_SET_PARAMS:
      return SetParamsRequest{b._u.set_params.id, wire::FromWire(b._u.set_params.params, "params")};
    case sleigh_OP_PAUSE:
      return PauseRequest{};
    case sleigh_OP_RESUME:
      return ResumeRequest{};
    case sleigh_OP_STEP:
      return StepRequest{b._u.step};
    case sleigh_OP_SET_RATE:
      if (RawEnum(b._u.rate.mode) < 0 || RawEnum(b._u.rate.mode) > sleigh_TIME_SYNCHRONOUS)
        throw std::invalid_argument("rate: unknown time mode " +
                                    std::to_string(RawEnum(b._u.rate.mode)));
      return SetRateRequest{b._u.rate.rate_hz, b._u.rate.rtf,
                            static_cast<TimeMode>(RawEnum(b._u.rate.mode))};
    case sleigh_OP_LIST:
      return ListRequest{};
    case sleigh_OP_TORQUE:
      return TorqueRequest{b._u.torque.id, b._u.torque.tau};
    case sleigh_OP_SET_GOAL:
      return GoalRequest{b._u.goal.id, wire::FromWire(b._u.goal.goal)};
    case sleigh_OP_REGISTER_CONTROLLER:
      return RegisterControllerRequest{b._u.register_controller};
    case sleigh_OP_UNREGISTER_CONTROLLER:
      return UnregisterControllerRequest{b._u.unregister_controller};
  }
  throw std::invalid_argument("unknown op " + std::to_string(RawEnum(b._d)));
}

sleigh_TorqueCommand ToWire(const TorqueSample& in) {
  sleigh_TorqueCommand c{};
  CopyBounded(c.id, in.id);
  c.tau = in.tau;
  c.seq = in.seq;
  c.answers = in.answers;
  return c;
}

TorqueSample FromWire(const sleigh_TorqueCommand& in) {
  return {in.id, in.tau, in.seq, in.answers};
}

void ToWire(const GoalRequest& in, GoalBuffer* out) {
  out->sample = sleigh_Goal{};
  CopyBounded(out->sample.id, in.id);
  wire::ToWire(in.goal, &out->goal);
  out->sample.spec = out->goal.spec;
}

GoalRequest FromWire(const sleigh_Goal& in) { return {in.id, wire::FromWire(in.spec)}; }

void ToWire(const Reply& in, ReplyBuffer* out) {
  sleigh_Reply& r = out->sample;
  r = sleigh_Reply{};
  CopyBounded(r.server, in.server);
  r.op = static_cast<sleigh_Op>(in.op);
  r.code = static_cast<sleigh_ErrorCode>(in.code);
  CopyBounded(r.message, in.message);
  CopyBounded(r.id, in.id);
  r.ids = detail::NamesView<dds_sequence_sleigh_InstanceId>(in.ids, in.ids.size(), &out->ids);
  r.tick = in.tick;
  r.sim_time = in.sim_time;
}

Reply FromWire(const sleigh_Reply& in) {
  Reply out;
  out.server = in.server;
  out.op = static_cast<Op>(RawEnum(in.op));
  out.code = static_cast<ErrorCode>(RawEnum(in.code));
  out.message = in.message;
  out.id = in.id;
  out.ids = detail::Names(in.ids);
  out.tick = in.tick;
  out.sim_time = in.sim_time;
  return out;
}

}  // namespace sleigh::wire
