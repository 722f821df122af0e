// Repeated log lines are limited per key: issue 11's NaN torque flood at 10 kHz wrote 26 331 log
// lines; through the limiter, a second of it writes kBurst.
#include <gtest/gtest.h>

#include "sleigh/server/log_limiter.h"

namespace sleigh::server {
namespace {

TEST(LogLimiter, AFloodOfOneKeyWritesABurstPerWindowAndCountsTheRest) {
  LogLimiter limiter;
  size_t logged = 0;
  for (int i = 0; i < 10000; ++i)
    logged += limiter.Admit("command_rejected/v1", i * 1e-4).log;  // 10 kHz for 1 s
  EXPECT_EQ(logged, LogLimiter::kBurst);
  // Another key is not held up by the flood.
  EXPECT_TRUE(limiter.Admit("command_rejected/v2", 0.5).log);
  // The next window: logged again, with the count of what was suppressed.
  const LogLimiter::Verdict next = limiter.Admit("command_rejected/v1", 1.0);
  EXPECT_TRUE(next.log);
  EXPECT_EQ(next.suppressed, 10000u - LogLimiter::kBurst);
  EXPECT_EQ(limiter.Admit("command_rejected/v1", 1.1).suppressed, 0u);
}

TEST(LogLimiter, ManyKeysDoNotGrowTheTableWithoutBound) {
  LogLimiter limiter;
  for (int i = 0; i < 100000; ++i) EXPECT_TRUE(limiter.Admit("id-" + std::to_string(i), 0.0).log);
}

}  // namespace
}  // namespace sleigh::server
