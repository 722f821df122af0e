// The one interface the server core publishes through. The DDS adapter implements it for
// sleighd (server/dds/); tests/server/ has an in-process fake. All calls come from the
// simulation thread; implementations must not block for long and must not throw. The core fills
// every field of the protocol types it hands over (the server's name included).
#pragma once

#include <string>

#include "sleigh/server/types.h"

namespace sleigh::server {

class Transport {
 public:
  virtual ~Transport() = default;
  virtual void PublishState(const StateView& state) = 0;
  virtual void PublishInstance(const protocol::InstanceInfo& instance) = 0;
  // The instance was killed: its catalogue entry, state and controller status go away.
  virtual void RemoveInstance(const std::string& id) = 0;
  // This server gives up its copy of an id another server also holds (a spawn race): the entry
  // leaves without a dispose, so the other server's copy stays in the catalogue.
  virtual void WithdrawInstance(const std::string& id) { RemoveInstance(id); }
  virtual void PublishControllerStatus(const std::string& id, double t,
                                       const control::ControllerStatus& status) = 0;
  virtual void PublishClock(const protocol::Clock& clock) = 0;
  virtual void PublishEvent(const protocol::Event& event) = 0;
  // Every other published type (protocol::Record: ServerInfo, and a new low-rate topic needs no
  // new call here), written reliably in the order of the calls.
  virtual void Publish(const protocol::Record& record) = 0;
  virtual void Reply(const RequestOrigin& origin, const protocol::Reply& reply) = 0;
  // Everything published since the last call must go out now (the loop calls this after each
  // batch of commands and after each tick; a transport may hold samples until then).
  virtual void Flush() {}
};

}  // namespace sleigh::server
