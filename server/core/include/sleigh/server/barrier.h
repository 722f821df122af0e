// The lockstep barrier: which external controllers the world's ticks wait for, and whether all of
// them have answered. Pure bookkeeping (no clocks of its own, no threads): the World feeds it
// registrations and torque answers, the ServerLoop asks Complete before each lockstep tick.
//
// One entry per instance (a controller registers for the instance it drives). After tick k the
// world publishes states with seq k; the controller of an instance has answered tick k when a
// torque command for that instance with answers = k arrived (answers beyond the current tick are
// ignored). TorqueCommand.answers = 0 means "no particular state" on the wire, so at tick 0
// (nothing stepped yet) any torque command answers.
// A rejected torque (NaN, over the limit) still counts as the answer: the instance keeps its
// previous torque and the rejection is an event, but the fleet does not stall on it.
//
// Determinism: in SYNCHRONOUS mode tick k+1 runs only after every registered controller
// answered k, and nobody can answer k+1 before tick k+1 has run, so the torque each instance
// holds over (t_k, t_k+1] is exactly its controller's answer to state k, whatever the wall-clock
// timing. Entries are kept in id order, so events about them come out in a fixed order.
//
// Liveness: an entry leaves on unregister, on the kill of its instance, when its torque writer's
// liveliness lapses (kill -9 of the controller: after its lease), or when it has not answered for
// `timeout` seconds of wall time (a controller that registered and never wrote). The last two are
// the only wall-clock decisions in lockstep and never fire in a healthy run.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace sleigh::server {

class Barrier {
 public:
  // Returns false when `id` was already registered (the registration is kept, not reset).
  bool Register(const std::string& id, double wall_now);
  bool Unregister(const std::string& id);  // false: not registered
  bool Registered(const std::string& id) const { return entries_.count(id) > 0; }

  // A torque command for `id` answering state `answers` (0: none in particular).
  void Answer(const std::string& id, uint64_t answers, uint64_t tick, double wall_now);

  // Every registered controller has answered tick `tick` (vacuously true with none registered).
  bool Complete(uint64_t tick) const;
  // The registered ids that have not answered `tick`, in id order.
  std::vector<std::string> Unanswered(uint64_t tick) const;
  // Removes and returns the entries that have not answered `tick` and whose last answer (or
  // registration) is more than `timeout` seconds before `wall_now`. timeout <= 0: never.
  std::vector<std::string> Expire(uint64_t tick, double wall_now, double timeout);
  // A new tick was published: the wait of every entry counts from `wall_now`.
  void Restart(double wall_now);

  size_t size() const { return entries_.size(); }
  bool empty() const { return entries_.empty(); }

 private:
  struct Entry {
    bool answered_any = false;   // a torque came since registration
    uint64_t answered = 0;       // the newest state seq answered
    double waiting_since = 0.0;  // [s] wall: registration, last answer or last tick
  };
  static bool HasAnswered(const Entry& e, uint64_t tick) {
    return e.answered_any && (tick == 0 || e.answered >= tick);
  }
  std::map<std::string, Entry> entries_;
};

}  // namespace sleigh::server
