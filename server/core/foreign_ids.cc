#include "sleigh/server/foreign_ids.h"

namespace sleigh::server {

RaceVerdict SettleRace(const std::string& mine, double mine_utc, const std::string& theirs,
                       double theirs_utc) {
  const bool known = mine_utc > 0.0 && theirs_utc > 0.0;
  if (known && mine_utc < theirs_utc - kRaceWindow) return RaceVerdict::kKeep;
  if (known && theirs_utc < mine_utc - kRaceWindow) return RaceVerdict::kWithdraw;
  return mine < theirs ? RaceVerdict::kKeep : RaceVerdict::kWithdraw;
}

double ForeignIds::SpawnedUtc(const std::string& id) const {
  const auto it = spawned_utc_.find(id);
  return it == spawned_utc_.end() ? 0.0 : it->second;
}

bool ForeignIds::Learn(const CatalogueEntry& entry) {
  if (entry.server.empty()) {
    holders_.erase(entry.id);
    spawned_utc_.erase(entry.id);
    return false;
  }
  if (entry.server == own_) return false;  // our own entry (the transport filters these already)
  holders_[entry.id] = entry.server;
  spawned_utc_[entry.id] = entry.spawned_utc;
  return true;
}

const std::string* ForeignIds::HolderOf(const std::string& id) const {
  const auto it = holders_.find(id);
  return it == holders_.end() ? nullptr : &it->second;
}

void ForeignIds::RequireFree(const std::string& id) const {
  if (const std::string* holder = HolderOf(id))
    throw CommandError(ErrorCode::kDuplicateId,
                       "id: '" + id + "' is already in the fleet, on server '" + *holder + "'");
}

}  // namespace sleigh::server
