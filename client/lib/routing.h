// Where a request goes when several sleighd share a domain (the rules of client.h's "Several
// servers" and the README's "Routing" and "World control"): pure functions of what the client
// has seen, no DDS, no clock.
//
// A rule looks at a View and decides: a server to send to, a refusal (nothing is sent), or the
// snapshot it needs first (Need). The client fills in that snapshot and asks again, so a rule
// reads exactly what its words say it reads, in their order: a request about an instance the
// catalogue holds never waits for a settled view of the servers, a named spawn reads nothing.
// Each rule asks for each snapshot at most once; with all of them filled in it always decides.
#pragma once

#include <chrono>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "sleigh/client/placement.h"
#include "sleigh/client/types.h"

namespace sleigh::client::routing {

using Catalogue = std::map<std::string, InstanceInfo>;  // alive sleigh/instances entries, by id
using Servers = std::map<std::string, ServerInfo>;      // alive sleigh/servers samples, by name

// One spawn this client made: the server that answered it, and how long ago.
struct OwnSpawn {
  std::string server;
  std::chrono::steady_clock::duration age{};
};
using OwnSpawns = std::map<std::string, OwnSpawn>;  // by id

// The catalogue and this client's own spawns, read at one moment (an own spawn counts only
// while its entry is not in this catalogue).
struct Fleet {
  Catalogue catalogue;
  OwnSpawns spawns;
};

// Every server's LIST answer (its ids in its own order), servers by name.
using Lists = std::vector<std::pair<std::string, std::vector<std::string>>>;

// A spawn this client made counts for its server until its catalogue entry is in, at most this
// long (an instance killed before its entry ever came must not count forever).
inline constexpr std::chrono::seconds kUnseenSpawn{2};
// How long a client is on the domain before it decides among servers: on loopback every server
// answers its first discovery message within tens of milliseconds.
inline constexpr std::chrono::milliseconds kDiscoverySettle{300};

// What the client has looked at so far. The snapshots start empty; a rule asks for them.
struct View {
  int domain = 0;                  // the DDS domain, for messages
  std::string only_server;         // ClientOptions::server; empty: every server on the domain
  std::optional<Fleet> fleet;      // Need::kFleet
  std::optional<Servers> servers;  // Need::kServers: a settled view (Settled), at least one server
  std::optional<Lists> lists;      // Need::kLists
};

enum class Need {
  kFleet,    // the catalogue and this client's own spawns
  kServers,  // the alive servers, once the view has settled
  kLists,    // every server's LIST answer (the client asks each one)
};

// A server's name (send there), the snapshot to fill in before asking again, or a refusal.
using Decision = std::variant<std::string, Need, RequestError>;

// A request about instance `id` (kill, reset, set, goal, torque, register): ClientOptions::server;
// else the catalogue's entry; else the server that answered this client's spawn of it; else the
// only server there is; else the server whose LIST has it (a process that has just started may
// not hold every server's catalogue yet: transient-local history arrives after discovery); else
// UNKNOWN_INSTANCE naming the servers.
Decision InstanceTarget(const std::string& id, const View& view);

// A spawn: the named server (SpawnOptions::server; BAD_REQUEST when ClientOptions::server names
// another); else ClientOptions::server; else the least loaded server (SpawnLoads, PickServer).
Decision SpawnTarget(const std::string& named, const View& view);

// Pause, resume, step, rate: the named server; else ClientOptions::server; else the only server
// there is; with several, BAD_REQUEST naming them (each server keeps its own time: there is no
// world-wide pause).
Decision WorldTarget(const std::string& named, const View& view);

// The instances each server holds, for placement: its catalogue entries plus this client's own
// spawns whose entry has not arrived yet and that are younger than kUnseenSpawn (the catalogue,
// which every spawn updates at once, can be behind by a round trip), and at least ServerInfo's
// count (up to a second old, but known to a process whose catalogue is still arriving). Both
// counts can only be behind the truth: the larger is taken. One entry per server, by name.
std::vector<ServerLoad> SpawnLoads(const Fleet& fleet, const Servers& servers);

// Whether the client may decide among the servers it sees: it has been on the domain for
// kDiscoverySettle, and every alive ServerInfo writer its reader matched has delivered its
// sample (a server discovered but not yet heard from would be left out of the choice).
bool Settled(std::chrono::steady_clock::duration on_domain, size_t servers_seen,
             uint32_t alive_writers);

}  // namespace sleigh::client::routing
