#include "sleigh/server/barrier.h"

namespace sleigh::server {

bool Barrier::Register(const std::string& id, double wall_now) {
  Entry entry;
  entry.waiting_since = wall_now;
  return entries_.emplace(id, entry).second;
}

bool Barrier::Unregister(const std::string& id) { return entries_.erase(id) > 0; }

void Barrier::Answer(const std::string& id, uint64_t answers, uint64_t tick, double wall_now) {
  const auto it = entries_.find(id);
  if (it == entries_.end()) return;
  Entry& e = it->second;
  // answers = 0 names no state: it answers only before the first tick. A seq beyond the current
  // tick cannot be an answer (a controller left from another run): it would pre-answer ticks.
  if ((answers == 0 && tick != 0) || answers > tick) return;
  if (!e.answered_any || answers > e.answered) e.answered = answers;
  e.answered_any = true;
  e.waiting_since = wall_now;
}

bool Barrier::Complete(uint64_t tick) const {
  for (const auto& [id, e] : entries_)
    if (!HasAnswered(e, tick)) return false;
  return true;
}

std::vector<std::string> Barrier::Unanswered(uint64_t tick) const {
  std::vector<std::string> ids;
  for (const auto& [id, e] : entries_)
    if (!HasAnswered(e, tick)) ids.push_back(id);
  return ids;
}

std::vector<std::string> Barrier::Expire(uint64_t tick, double wall_now, double timeout) {
  std::vector<std::string> expired;
  if (timeout <= 0.0) return expired;
  for (auto it = entries_.begin(); it != entries_.end();) {
    if (!HasAnswered(it->second, tick) && wall_now - it->second.waiting_since > timeout) {
      expired.push_back(it->first);
      it = entries_.erase(it);
    } else {
      ++it;
    }
  }
  return expired;
}

void Barrier::Restart(double wall_now) {
  for (auto& [id, e] : entries_) e.waiting_since = wall_now;
}

}  // namespace sleigh::server
