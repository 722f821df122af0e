#include "sleigh/server/plan_queue.h"

#include <utility>

namespace sleigh::server {

uint64_t PlanQueue::Start(Pending pending) {
  const uint64_t ticket = ++last_ticket_;
  lines_[pending.id].planning = true;  // later commands for this id wait behind the plan
  pending_.emplace(ticket, std::move(pending));
  return ticket;
}

bool PlanQueue::Holds(const std::string& id) const {
  const auto it = lines_.find(id);
  return it != lines_.end() && it->second.planning;
}

bool PlanQueue::Wait(const std::string& id, Waiting waiting) {
  std::deque<Waiting>& queue = lines_[id].waiting;
  if (queue.size() >= kMaxWaiting) return false;
  queue.push_back(std::move(waiting));
  return true;
}

std::optional<PlanQueue::Pending> PlanQueue::Finish(uint64_t ticket) {
  const auto it = pending_.find(ticket);
  if (it == pending_.end()) return std::nullopt;  // not ours
  Pending pending = std::move(it->second);
  pending_.erase(it);
  const auto line = lines_.find(pending.id);
  if (line != lines_.end()) {
    line->second.planning = false;
    if (line->second.waiting.empty()) lines_.erase(line);
  }
  return pending;
}

std::optional<PlanQueue::Waiting> PlanQueue::NextReleased(const std::string& id) {
  const auto line = lines_.find(id);
  if (line == lines_.end() || line->second.planning) return std::nullopt;
  Waiting next = std::move(line->second.waiting.front());
  line->second.waiting.pop_front();
  if (line->second.waiting.empty()) lines_.erase(line);
  return next;
}

std::string PlanQueue::Admits(const std::optional<RequestOrigin>& origin) const {
  if (pending_.size() >= kMaxPlans)
    return std::to_string(kMaxPlans) +
           " plans are being made (plans run one at a time); try again when one is done";
  size_t mine = 0;
  for (const auto& [ticket, p] : pending_)
    mine += origin.has_value() == p.origin.has_value() &&
            (!origin || origin->client == p.origin->client);
  if (mine >= kMaxPlansPerClient)
    return "this client has " + std::to_string(kMaxPlansPerClient) +
           " plans being made (at most that many of one client); try again when one is done";
  return "";
}

size_t PlanQueue::spawning() const {
  size_t n = 0;
  for (const auto& [ticket, p] : pending_) n += p.kind == Pending::Kind::kSpawn;
  return n;
}

size_t PlanQueue::waiting(const std::string& id) const {
  const auto it = lines_.find(id);
  return it == lines_.end() ? 0 : it->second.waiting.size();
}

}  // namespace sleigh::server
