#include "sleigh/server/dds/translate.h"

#include <algorithm>
#include <stdexcept>

#include "sleigh/protocol/overloaded.h"
#include "sleigh/wire/raw_enum.h"
#include "sleigh/wire/translate.h"

namespace sleigh::server::dds {
namespace {

using wire::CopyBounded;

// A request as the core executes it: spawn with the core's InstanceSpec, torque with its source;
// every other request is a core command as it is, and lands in its kind (commands.h) by type: a
// request with no core command, or one in two kinds, does not compile.
Command ToCommand(protocol::Request request) {
  return std::visit(protocol::Overloaded{
                        [](protocol::SpawnRequest&& r) -> Command {
                          InstanceSpec spec;
                          static_cast<protocol::SpawnSpec&>(spec) = std::move(r.spec);
                          return SpawnCommand{std::move(spec)};
                        },
                        [](protocol::TorqueRequest&& r) -> Command {
                          return TorqueCommand{std::move(r.id), r.tau, TorqueSource::kRequest};
                        },
                        [](auto&& same) -> Command { return std::move(same); },
                    },
                    std::move(request));
}

template <class Translate>
Envelope Guarded(const char* what, const std::optional<RequestOrigin>& origin,
                 Translate translate) {
  try {
    return {translate(), origin};
  } catch (const std::invalid_argument& e) {
    return {InvalidCommand{ErrorCode::kBadRequest, e.what()}, origin};
  } catch (const std::exception& e) {
    return {InvalidCommand{ErrorCode::kInternal,
                           std::string(what) + " could not be translated: " + e.what()},
            origin};
  }
}

}  // namespace

RequestOrigin OriginOf(const sleigh_Request& request) {
  RequestOrigin origin;
  std::copy(std::begin(request.client), std::end(request.client), origin.client.begin());
  origin.seq = request.seq;
  origin.op = static_cast<Op>(wire::RawEnum(request.body._d));
  origin.key = request.key;
  return origin;
}

Envelope FromWire(const sleigh_Request& request) {
  return Guarded("request", OriginOf(request),
                 [&] { return ToCommand(wire::FromWire(request.body)); });
}

Envelope FromWire(const sleigh_TorqueCommand& torque) {
  const protocol::TorqueSample t = wire::FromWire(torque);
  return {TorqueCommand{t.id, t.tau, TorqueSource::kTopic, t.answers}, std::nullopt};
}

Envelope FromWire(const sleigh_Goal& goal) {
  return Guarded("goal", std::nullopt, [&] { return Command{wire::FromWire(goal)}; });
}

sleigh_State ToWire(const StateView& in) {
  sleigh_State s{};
  CopyBounded(s.id, *in.id);
  s.seq = in.seq;
  s.t = in.t;
  s.x = in.x[0];
  s.y = in.x[1];
  s.theta = in.x[2];
  const auto shape = static_cast<uint32_t>(std::min(in.nq - 3, 16));
  const auto velocity = static_cast<uint32_t>(std::min(in.nv, 16));
  s.shape = {shape, shape, const_cast<double*>(in.x + 3), false};
  s.velocity = {velocity, velocity, const_cast<double*>(in.x + in.nq), false};
  s.tau = in.tau;
  s.lambda = in.lambda;
  s.energy = in.energy;
  s.mode = static_cast<sleigh_ControlMode>(in.mode);
  s.status = static_cast<sleigh_InstanceStatus>(in.status);
  return s;
}

}  // namespace sleigh::server::dds
