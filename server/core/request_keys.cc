#include "sleigh/server/request_keys.h"

#include <utility>

namespace sleigh::server {

RequestKeys::Seen RequestKeys::Admit(const RequestOrigin& origin) {
  const auto it = entries_.find(origin.key);
  if (it == entries_.end()) {
    if (entries_.size() >= kCapacity) ForgetOldest();
    if (entries_.size() >= kCapacity) return {Verdict::kCapacity, std::nullopt, Op::kNone};
    Entry& e = entries_[origin.key];
    e.op = origin.op;
    e.client = origin.client;
    e.seq = origin.seq;
    return {Verdict::kNew, std::nullopt, Op::kNone};
  }
  Entry& e = it->second;
  if (e.op != origin.op) return {Verdict::kMismatch, std::nullopt, e.op};
  if (e.answer) return {Verdict::kAnswered, e.answer, e.op};
  if (e.waiting.size() >= kMaxWaiting) return {Verdict::kCapacity, std::nullopt, e.op};
  e.waiting.push_back(origin);
  return {Verdict::kInFlight, std::nullopt, e.op};
}

std::vector<RequestOrigin> RequestKeys::Answered(const RequestOrigin& origin,
                                                 const protocol::Reply& reply) {
  const auto it = entries_.find(origin.key);
  // Not admitted (e.g. refused before it was): nothing to remember. A waiter's own reply does
  // not come here (the World sends it the first answer directly).
  if (it == entries_.end() || it->second.answer) return {};
  Entry& e = it->second;
  if (e.client != origin.client || e.seq != origin.seq) return {};
  e.answer = reply;
  answered_order_.push_back(origin.key);
  return std::exchange(e.waiting, {});
}

void RequestKeys::ForgetOldest() {
  while (!answered_order_.empty()) {
    const std::string key = std::move(answered_order_.front());
    answered_order_.pop_front();
    if (entries_.erase(key) > 0) return;
  }
}

}  // namespace sleigh::server
