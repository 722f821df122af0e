// Idempotency keys (Request.key, issue 11 defect 8): a client that timed out and sends its
// request again under the same key gets the first request's answer instead of a second spawn
// (DUPLICATE_ID) or a second step. Pure bookkeeping, owned by the World (simulation thread).
//
// Rules:
//   * A request without a key is not remembered (the client library sends none unless asked).
//   * The first request of a key is executed as usual (kNew); the World records its answer
//     (Answered) when it replies, however late (a plan can take seconds).
//   * A later request of that key: answered already (kAnswered) -> the same answer again, nothing
//     executed; still running (kInFlight) -> it waits, and gets the answer with the first one
//     (at most kMaxWaiting per key; more are kCapacity); another op under the key (kMismatch) ->
//     refused with BAD_REQUEST: a key names one request, whatever client sends it.
//   * kCapacity keys are remembered; the oldest answered key is forgotten first (a retry comes
//     within seconds: 4096 keys cover 40 s of 100 keyed requests a second). Keys in flight are
//     never forgotten. They are not checkpointed: after a restart a retry runs again.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "sleigh/protocol/requests.h"
#include "sleigh/server/types.h"

namespace sleigh::server {

class RequestKeys {
 public:
  static constexpr size_t kCapacity = 4096;
  static constexpr size_t kMaxWaiting = 8;

  enum class Verdict { kNew, kAnswered, kInFlight, kMismatch, kCapacity };
  struct Seen {
    Verdict verdict = Verdict::kNew;
    std::optional<protocol::Reply> answer;  // kAnswered: the first request's answer
    Op first_op = Op::kNone;                // kMismatch: what the key was used for
  };

  // A request that carries a key (origin.key not empty).
  Seen Admit(const RequestOrigin& origin);
  // The answer to `origin` (which carries a key): when it is the key's first request, remembered,
  // and the requests of that key that waited for it are returned, to be sent the same answer.
  // Any other origin's reply (a refused retry) changes nothing.
  std::vector<RequestOrigin> Answered(const RequestOrigin& origin, const protocol::Reply& reply);

  size_t size() const { return entries_.size(); }

 private:
  struct Entry {
    Op op = Op::kNone;
    std::array<uint8_t, 16> client{};  // the first request of the key (only its answer counts)
    uint64_t seq = 0;
    std::optional<protocol::Reply> answer;  // empty while in flight
    std::vector<RequestOrigin> waiting;
  };
  void ForgetOldest();

  std::map<std::string, Entry> entries_;
  std::deque<std::string> answered_order_;  // answered keys, oldest first
};

}  // namespace sleigh::server
