// Which instances lost their last sleigh/torque writer, decided from what the DDS input thread
// sees: the samples (a writer drives the instances it wrote), each writer's liveliness (one
// event per change of the torque reader's liveliness-changed status) and the lockstep
// registrations (a client participant registered the controller of an instance). No DDS types:
// writers and participants are Cyclone instance handles.
//
// Why the registrations: a reader ties a writer to an instance only through that writer's
// samples. A controller killed after registering but before its first answer leaves a writer
// that lapses one lease after its discovery, and no instance changes state (the writer
// registered none); by its samples alone nobody knew whose writer it was, and the barrier
// waited for the dead controller until `lockstep_timeout`. So an instance whose registration
// no writer has answered yet is taken to be driven by the registering participant's torque
// writers that have written nothing yet (the client library creates one writer per instance, in
// the participant that sends the registration; the instance handle of that participant is the
// same for both writers, dds_builtintopic_endpoint_t.participant_instance_handle).
//
// When writer w, of participant P, stops being alive (lease lapsed) or goes away (deleted, or
// P's participant lease lapsed), these instances have lost their torque writer:
//   - every instance w wrote, unless another alive writer wrote it too;
//   - every instance P registered that no alive writer wrote, unless P still has an alive writer
//     that has written nothing (that writer may be the instance's: ambiguity keeps it).
// Each writer's loss is reported once: a writer that comes back and writes again is tracked
// anew. A lost instance's registration is forgotten (the core drops its controller). Samples of
// a writer taken after it went away (still in the reader) do not bring it back.
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <map>
#include <set>
#include <string>
#include <vector>

namespace sleigh::server::dds {

class TorqueWriters {
 public:
  using Writer = uint64_t;       // publication handle of a torque writer
  using Participant = uint64_t;  // instance handle of a participant; 0: not known

  // w is alive (discovered, or alive again). `p`: its participant, 0 if the lookup failed (a
  // known participant is kept).
  void Alive(Writer w, Participant p);
  // A sample of w for instance `id` was taken. A writer not seen before counts as alive.
  void Wrote(Writer w, Participant p, const std::string& id);
  // w's liveliness lapsed, or w went away: the instances that lost their last torque writer.
  std::vector<std::string> NotAlive(Writer w);
  std::vector<std::string> Gone(Writer w);

  // The lockstep controller of `id` was registered (unregistered) by participant `p`; the last
  // registration of an id counts, as in the core's barrier.
  void Registered(Participant p, const std::string& id);
  void Unregistered(Participant p, const std::string& id);

  bool Knows(Writer w) const { return writers_.count(w) > 0; }
  size_t registrations() const { return registered_.size(); }

 private:
  struct Entry {
    Participant participant = 0;
    bool alive = true;
    std::set<std::string> wrote;  // since it was last alive
  };
  // Adds to `lost` the instances `p` registered that no alive writer drives, unless `p` has an
  // alive writer that has written nothing; forgets the registrations of everything in `lost`.
  void LoseRegistrations(Participant p, std::set<std::string>& lost);
  bool DrivenByAliveWriter(const std::string& id) const;
  bool HasBlankAliveWriter(Participant p) const;

  static constexpr size_t kGoneMemory = 1024;  // writers remembered as gone (their late samples)
  std::map<Writer, Entry> writers_;
  std::map<std::string, Participant> registered_;
  std::set<Writer> gone_;
  std::deque<Writer> gone_order_;
};

}  // namespace sleigh::server::dds
