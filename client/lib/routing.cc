#include "routing.h"

#include <algorithm>

namespace sleigh::client::routing {
namespace {

// "a, b, c": the servers by name.
std::string Names(const Servers& servers) {
  std::string s;
  for (const auto& [name, info] : servers) s += (s.empty() ? "" : ", ") + name;
  return s;
}

}  // namespace

Decision InstanceTarget(const std::string& id, const View& view) {
  if (!view.only_server.empty()) return view.only_server;
  if (!view.fleet) return Need::kFleet;
  if (const auto it = view.fleet->catalogue.find(id); it != view.fleet->catalogue.end())
    return it->second.server;
  if (const auto it = view.fleet->spawns.find(id); it != view.fleet->spawns.end())
    return it->second.server;
  if (!view.servers) return Need::kServers;
  if (view.servers->size() == 1) return view.servers->begin()->first;
  if (!view.lists) return Need::kLists;
  for (const auto& [name, ids] : *view.lists)
    if (std::find(ids.begin(), ids.end(), id) != ids.end()) return name;
  return RequestError(ErrorCode::kUnknownInstance, "id: no instance '" + id + "' on any of the " +
                                                       std::to_string(view.servers->size()) +
                                                       " servers (" + Names(*view.servers) + ")");
}

Decision SpawnTarget(const std::string& named, const View& view) {
  if (!named.empty()) {
    if (!view.only_server.empty() && named != view.only_server)
      return RequestError(
          ErrorCode::kBadRequest,
          "server: this client talks to '" + view.only_server + "' only, not to '" + named + "'");
    return named;
  }
  if (!view.only_server.empty()) return view.only_server;
  // The servers first, then the fleet: the catalogue is read after the view has settled, so it
  // is as fresh as the servers.
  if (!view.servers) return Need::kServers;
  if (!view.fleet) return Need::kFleet;
  if (auto pick = PickServer(SpawnLoads(*view.fleet, *view.servers))) return *pick;
  return RequestError(ErrorCode::kInternal,
                      "spawn: no server to place it on");  // a settled view has one
}

Decision WorldTarget(const std::string& named, const View& view) {
  if (!named.empty()) return named;
  if (!view.only_server.empty()) return view.only_server;
  if (!view.servers) return Need::kServers;
  if (view.servers->size() == 1) return view.servers->begin()->first;
  return RequestError(ErrorCode::kBadRequest,
                      "world control needs a server name: " + std::to_string(view.servers->size()) +
                          " servers on DDS domain " + std::to_string(view.domain) + " (" +
                          Names(*view.servers) + ")");
}

std::vector<ServerLoad> SpawnLoads(const Fleet& fleet, const Servers& servers) {
  std::map<std::string, uint64_t> count;
  for (const auto& [id, info] : fleet.catalogue) ++count[info.server];
  for (const auto& [id, spawn] : fleet.spawns)
    if (fleet.catalogue.count(id) == 0 && spawn.age < kUnseenSpawn) ++count[spawn.server];
  std::vector<ServerLoad> loads;
  for (const auto& [name, info] : servers)
    loads.push_back(
        {name, std::max<uint64_t>(count[name], info.instances), info.capacity, info.load});
  return loads;
}

bool Settled(std::chrono::steady_clock::duration on_domain, size_t servers_seen,
             uint32_t alive_writers) {
  return on_domain >= kDiscoverySettle && servers_seen >= alive_writers;
}

}  // namespace sleigh::client::routing
