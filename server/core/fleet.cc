#include "sleigh/server/fleet.h"

#include <algorithm>

#include "sleigh/models/limits.h"

namespace sleigh::server {

void ValidateId(const std::string& id) {
  const std::string error = models::IdError(id);
  if (!error.empty()) throw CommandError(ErrorCode::kInvalidParameter, "id: " + error);
}

Instance* Fleet::Find(const std::string& id) {
  const auto it = by_id_.find(id);
  return it == by_id_.end() ? nullptr : it->second;
}

const Instance* Fleet::Find(const std::string& id) const {
  const auto it = by_id_.find(id);
  return it == by_id_.end() ? nullptr : it->second;
}

Instance& Fleet::Add(std::unique_ptr<Instance> instance) {
  Instance& ref = *instance;
  by_id_.emplace(ref.id(), &ref);
  order_.push_back(std::move(instance));
  return ref;
}

bool Fleet::Remove(const std::string& id) {
  if (by_id_.erase(id) == 0) return false;
  order_.erase(
      std::find_if(order_.begin(), order_.end(), [&](const auto& p) { return p->id() == id; }));
  return true;
}

std::vector<std::string> Fleet::Ids() const {
  std::vector<std::string> ids;
  ids.reserve(order_.size());
  for (const auto& p : order_) ids.push_back(p->id());
  return ids;
}

}  // namespace sleigh::server
