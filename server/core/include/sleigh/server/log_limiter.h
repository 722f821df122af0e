// Rate limit for repeated log lines: a flood of one kind of line (a NaN torque at 10 kHz wrote
// 26 331 lines) must not flood the log. Pure arithmetic on the times the caller passes (seconds);
// the DDS adapter asks it before logging an event. Events on sleigh/events are not limited.
//
// Rules, per key (the adapter's key: event kind and instance id):
//   * at most kBurst lines of a key in each kWindow seconds (a window starts at the first line
//     after the last window ended); beyond that, lines are suppressed and counted;
//   * the next line of that key that is logged carries the count of the lines suppressed since
//     the last one ("... (1000 similar lines suppressed)");
//   * at most kMaxKeys keys are tracked; beyond that the table starts afresh (a flood of
//     distinct ids is limited per key only while the table holds them).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <unordered_map>

namespace sleigh::server {

class LogLimiter {
 public:
  static constexpr size_t kBurst = 5;
  static constexpr double kWindow = 1.0;  // [s]
  static constexpr size_t kMaxKeys = 4096;

  struct Verdict {
    bool log = true;          // log this line
    uint64_t suppressed = 0;  // lines of this key suppressed since the last one logged
  };

  Verdict Admit(const std::string& key, double now) {
    if (keys_.size() >= kMaxKeys && keys_.find(key) == keys_.end()) keys_.clear();
    Key& k = keys_[key];
    if (k.count == 0 || now - k.window_start >= kWindow) {
      k.window_start = now;
      k.count = 0;
    }
    if (k.count >= kBurst) {
      ++k.suppressed;
      return {false, 0};
    }
    ++k.count;
    const Verdict v{true, k.suppressed};
    k.suppressed = 0;
    return v;
  }

 private:
  struct Key {
    double window_start = 0.0;
    size_t count = 0;
    uint64_t suppressed = 0;
  };
  std::unordered_map<std::string, Key> keys_;
};

}  // namespace sleigh::server
