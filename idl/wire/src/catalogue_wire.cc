// sleigh/state and sleigh/instances.
#include <stdexcept>

#include "sequences.h"

namespace sleigh::wire {

using detail::Names;
using detail::NamesView;

constexpr size_t kMaxCoordinates = 16;  // sequence<double, 16>, sequence<BoundedName, 16>

void ToWire(const protocol::State& in, WireBuffer<protocol::State>* out) {
  sleigh_State& s = out->sample;
  s = sleigh_State{};
  CopyBounded(s.id, in.id);
  s.seq = in.seq;
  s.t = in.t;
  s.x = in.x.size() > 0 ? in.x[0] : 0.0;
  s.y = in.x.size() > 1 ? in.x[1] : 0.0;
  s.theta = in.x.size() > 2 ? in.x[2] : 0.0;
  const size_t nq = std::min(in.nq, in.x.size());
  out->shape.assign(in.x.begin() + std::min<size_t>(3, nq), in.x.begin() + nq);
  out->velocity.assign(in.x.begin() + nq, in.x.end());
  out->shape.resize(std::min(out->shape.size(), kMaxCoordinates));
  out->velocity.resize(std::min(out->velocity.size(), kMaxCoordinates));
  const auto shape = static_cast<uint32_t>(out->shape.size());
  const auto velocity = static_cast<uint32_t>(out->velocity.size());
  s.shape = {shape, shape, out->shape.data(), false};
  s.velocity = {velocity, velocity, out->velocity.data(), false};
  s.tau = in.tau;
  s.lambda = in.lambda;
  s.energy = in.energy;
  s.mode = static_cast<sleigh_ControlMode>(in.mode);
  s.status = static_cast<sleigh_InstanceStatus>(in.status);
}

protocol::State FromWire(const sleigh_State& s) {
  protocol::State out;
  out.id = s.id;
  out.seq = s.seq;
  out.t = s.t;
  out.x.reserve(3 + s.shape._length + s.velocity._length);
  out.x = {s.x, s.y, s.theta};
  out.x.insert(out.x.end(), s.shape._buffer, s.shape._buffer + s.shape._length);
  out.nq = out.x.size();
  out.x.insert(out.x.end(), s.velocity._buffer, s.velocity._buffer + s.velocity._length);
  out.tau = s.tau;
  out.lambda = s.lambda;
  out.energy = s.energy;
  out.mode = static_cast<protocol::ControlMode>(s.mode);
  out.status = static_cast<protocol::InstanceStatus>(s.status);
  return out;
}

void ToWire(const protocol::InstanceInfo& in, WireBuffer<protocol::InstanceInfo>* out) {
  sleigh_InstanceInfo& i = out->sample;
  i = sleigh_InstanceInfo{};
  CopyBounded(i.id, in.id);
  CopyBounded(i.model, in.model);
  CopyBounded(i.server, in.server);
  i.mode = static_cast<sleigh_ControlMode>(in.mode);
  i.status = static_cast<sleigh_InstanceStatus>(in.status);
  CopyBounded(i.status_reason, in.status_reason);
  i.params = detail::ValuesView(in.params, &out->params);
  i.shape_names = NamesView<dds_sequence_sleigh_BoundedName>(in.shape_names, kMaxCoordinates,
                                                             &out->shape_names);
  i.velocity_names = NamesView<dds_sequence_sleigh_BoundedName>(in.velocity_names, kMaxCoordinates,
                                                                &out->velocity_names);
  i.actuated = in.actuated;
  i.torque_limit = in.torque_limit;
  i.command_timeout = in.command_timeout;
  i.spawned_at = in.spawned_at;
  ToWire(in.goal, &out->goal);  // the server validated it: within the IDL's bounds
  i.goal = out->goal.spec;      // its waypoint sequence points into out->goal.points
  i.spawned_utc = in.spawned_utc;
}

protocol::InstanceInfo FromWire(const sleigh_InstanceInfo& i) {
  protocol::InstanceInfo out;
  out.id = i.id;
  out.model = i.model;
  out.server = i.server;
  out.mode = static_cast<protocol::ControlMode>(RawEnum(i.mode));
  out.status = static_cast<protocol::InstanceStatus>(RawEnum(i.status));
  out.status_reason = i.status_reason;
  out.params = detail::Values(i.params);
  out.shape_names = Names(i.shape_names);
  out.velocity_names = Names(i.velocity_names);
  out.actuated = i.actuated;
  out.torque_limit = i.torque_limit;
  out.command_timeout = i.command_timeout;
  out.spawned_at = i.spawned_at;
  // A goal kind this version does not know (a newer server) is shown as none: the entry itself
  // (and `mode`, which names the kind) still arrives.
  try {
    out.goal = FromWire(i.goal);
  } catch (const std::invalid_argument&) {
    out.goal = control::NoGoal{};
  }
  out.spawned_utc = i.spawned_utc;
  return out;
}

}  // namespace sleigh::wire
