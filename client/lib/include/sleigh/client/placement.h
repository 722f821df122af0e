// Where a spawn goes when neither SpawnOptions::server nor ClientOptions::server names a server.
// Pure logic, no DDS: the client library feeds it what it sees on the wire.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace sleigh::client {

// One server as the client sees it.
struct ServerLoad {
  std::string name;
  uint64_t instances = 0;  // its entries in the catalogue (+ spawns not in the catalogue yet)
  uint64_t capacity = 0;   // ServerInfo.capacity
  double load = 0.0;       // ServerInfo.load: busy fraction of the tick period
};

// The least loaded server: the smallest instances / capacity (compared exactly, as
// a.instances * b.capacity < b.instances * a.capacity), then the smallest load, then the name
// that sorts first, so that every client picks the same one from the same view. A full server
// (instances >= capacity, or capacity 0) is taken only when all are full (it then answers
// CAPACITY). nullopt when `servers` is empty.
std::optional<std::string> PickServer(const std::vector<ServerLoad>& servers);

}  // namespace sleigh::client
