// Several servers, one fleet: the ids the other servers of the domain hold, as their catalogue
// entries say, and the rule that settles a spawn race. Pure bookkeeping (no clocks, no threads,
// no transport): the transport posts the entries (CatalogueEntry), the World asks before it
// spawns and acts on a race's verdict.
//
// Rules:
//   * Ids are unique across the servers of a domain: an id another server holds is not spawned
//     here (DUPLICATE_ID, naming that server: RequireFree), and generated ids skip it (Holds).
//   * An entry with an empty server says the id lives nowhere any more (killed, or its server's
//     catalogue lease lapsed): it is free again. This server's own entries are not foreign (the
//     transport filters them out; ignored here too).
//   * A spawn race: two servers hold one id because one spawned it before it saw the other's
//     entry (a true race, a window of about a loopback round trip), or while it could not see
//     it (the other server was stalled past its catalogue lease: kill -STOP for 2.5 s). When
//     the entries cross, each side settles it from the two entries alone (SettleRace), so both
//     reach the same verdict without talking to each other: the instance spawned more than
//     kRaceWindow earlier (InstanceInfo.spawned_utc) keeps the id, so an instance that existed
//     before the other spawn is never removed; within the window, the server whose name sorts
//     first keeps it. The keeper restates its entry (so the catalogue's newest entry is its
//     own); the other withdraws its copy (event killed, code DUPLICATE_ID, its entry
//     unregistered without a dispose). A spawn still being planned when the id shows up
//     elsewhere is refused when its plan is back (RequireFree again).
//   * Topic samples (torque, goal, the loss of a torque writer) about an instance another server
//     holds are that server's business: ignored here without an event (IgnoresSample). A request
//     addressed to this server gets its reply whatever the id.
#pragma once

#include <map>
#include <string>
#include <utility>

#include "sleigh/server/commands.h"

namespace sleigh::server {

enum class RaceVerdict {
  kKeep,      // this server keeps its copy of the id
  kWithdraw,  // this server gives its copy up
};
// [s] spawn times closer than this are a true race (the names decide); beyond it the older
// instance keeps the id. Well above a loopback round trip, well below a stall past the lease.
inline constexpr double kRaceWindow = 1.0;
// Both servers `mine` and `theirs` hold one id, spawned at UTC `mine_utc` and `theirs_utc` [s]:
// the older keeps it; within kRaceWindow (or when either time is unknown, 0), the name that
// sorts first.
RaceVerdict SettleRace(const std::string& mine, double mine_utc, const std::string& theirs,
                       double theirs_utc);
inline RaceVerdict SettleRace(const std::string& mine, const std::string& theirs) {
  return SettleRace(mine, 0.0, theirs, 0.0);
}

class ForeignIds {
 public:
  explicit ForeignIds(std::string own_server) : own_(std::move(own_server)) {}

  // Takes in what a catalogue entry says. True when it names another server as the holder of
  // entry.id (a copy of that id here is then a race: SettleRace).
  bool Learn(const CatalogueEntry& entry);

  // The server that holds `id`, or nullptr when no other server does.
  const std::string* HolderOf(const std::string& id) const;
  bool Holds(const std::string& id) const { return HolderOf(id) != nullptr; }
  // Throws CommandError(DUPLICATE_ID) naming the holder when another server holds `id`.
  void RequireFree(const std::string& id) const;
  // A topic sample about `id`, which this server does (`here`) or does not hold: true when it is
  // another server's business.
  bool IgnoresSample(const std::string& id, bool here) const { return !here && Holds(id); }

  // id -> the server holding it.
  const std::map<std::string, std::string>& holders() const { return holders_; }
  // When the holder of `id` spawned it [s UTC], 0 when unknown.
  double SpawnedUtc(const std::string& id) const;

 private:
  std::string own_;
  std::map<std::string, std::string> holders_;
  std::map<std::string, double> spawned_utc_;
};

}  // namespace sleigh::server
