#include "sleigh/server/foreign_ids.h"

namespace sleigh::server {

RaceVerdict SettleRace(const std::string& mine, const std::string& theirs) {
  return mine < theirs ? RaceVerdict::kKeep : RaceVerdict::kWithdraw;
}

bool ForeignIds::Learn(const CatalogueEntry& entry) {
  if (entry.server.empty()) {
    holders_.erase(entry.id);
    return false;
  }
  if (entry.server == own_) return false;  // our own entry (the transport filters these already)
  holders_[entry.id] = entry.server;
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
