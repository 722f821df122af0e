#include "sleigh/client/placement.h"

namespace sleigh::client {
namespace {

bool Full(const ServerLoad& s) { return s.instances >= s.capacity; }

// True when a is the better place for a spawn than b.
bool Better(const ServerLoad& a, const ServerLoad& b) {
  if (Full(a) != Full(b)) return !Full(a);
  if (a.capacity > 0 && b.capacity > 0) {
    // Fill fractions compared without division (capacities are at most 2^32 each, counts far
    // below: the products fit in 64 bits).
    const uint64_t lhs = a.instances * b.capacity;
    const uint64_t rhs = b.instances * a.capacity;
    if (lhs != rhs) return lhs < rhs;
  }
  if (a.load != b.load) return a.load < b.load;
  return a.name < b.name;
}

}  // namespace

std::optional<std::string> PickServer(const std::vector<ServerLoad>& servers) {
  if (servers.empty()) return std::nullopt;
  const ServerLoad* best = &servers.front();
  for (const ServerLoad& s : servers)
    if (Better(s, *best)) best = &s;
  return best->name;
}

}  // namespace sleigh::client
