// Tick timing as arithmetic on given wall times: absolute deadlines, lateness, skipped
// deadlines, pause / step / resume, as-fast-as-possible, rate changes.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "sleigh/server/scheduler.h"

namespace sleigh::server {
namespace {

constexpr double kEps = 1e-12;

TEST(Scheduler, DeadlinesAreAbsoluteSoLatenessDoesNotAccumulate) {
  Scheduler s(100.0, 1.0, false, false, 0.0);
  EXPECT_NEAR(s.NextTickAt(), 0.0, kEps);
  EXPECT_NEAR(s.BeginTick(0.003), 0.01, kEps);  // dt = rtf / rate
  s.EndTick(0.004);
  EXPECT_NEAR(s.last_lateness(), 0.003, kEps);
  EXPECT_NEAR(s.NextTickAt(), 0.01, kEps);  // not 0.013
  s.BeginTick(0.0105);
  EXPECT_NEAR(s.last_lateness(), 0.0005, kEps);
  EXPECT_EQ(s.missed_ticks(), 0u);
}

TEST(Scheduler, ATickLateByWholePeriodsSkipsThem) {
  Scheduler s(100.0, 1.0, false, false, 0.0);
  s.BeginTick(0.0);
  s.EndTick(0.035);  // overran: deadlines 0.01, 0.02 and 0.03 have passed
  s.BeginTick(0.035);
  EXPECT_EQ(s.missed_ticks(), 2u);  // 0.01 and 0.02 skipped; this tick is 0.03's
  EXPECT_NEAR(s.last_lateness(), 0.005, kEps);
  EXPECT_NEAR(s.NextTickAt(), 0.04, kEps);
  EXPECT_EQ(s.ticks(), 2u);
}

TEST(Scheduler, PausedRunsOnlyRequestedSteps) {
  Scheduler s(100.0, 2.0, false, true, 0.0);
  EXPECT_TRUE(std::isinf(s.NextTickAt()) && s.NextTickAt() > 0);
  s.AddSteps(2);
  EXPECT_TRUE(std::isinf(s.NextTickAt()) && s.NextTickAt() < 0);
  EXPECT_NEAR(s.BeginTick(5.0), 0.02, kEps);
  s.BeginTick(5.0);
  EXPECT_TRUE(s.NextTickAt() > 0 && std::isinf(s.NextTickAt()));
  EXPECT_EQ(s.missed_ticks(), 0u);  // steps are not real-time ticks
  s.Resume(7.0);
  EXPECT_NEAR(s.NextTickAt(), 7.0, kEps);  // the grid restarts: the pause is not "missed"
  s.BeginTick(7.0);
  EXPECT_NEAR(s.NextTickAt(), 7.01, kEps);
}

// The owner starts the grid when it starts ticking; the time since construction is not missed.
TEST(Scheduler, StartRestartsTheGrid) {
  Scheduler s(100.0, 1.0, false, false, 0.0);
  s.Start(0.5);
  EXPECT_NEAR(s.NextTickAt(), 0.5, kEps);
  s.BeginTick(0.501);
  EXPECT_EQ(s.missed_ticks(), 0u);
  EXPECT_NEAR(s.last_lateness(), 0.001, kEps);
  EXPECT_NEAR(s.NextTickAt(), 0.51, kEps);
}

TEST(Scheduler, AsFastAsPossibleIsAlwaysDueAndNeverLate) {
  Scheduler s(100.0, 1.0, true, false, 0.0);
  for (int i = 0; i < 10; ++i) {
    EXPECT_LT(s.NextTickAt(), 0.0);
    s.BeginTick(100.0 + i);
  }
  EXPECT_EQ(s.missed_ticks(), 0u);
  EXPECT_EQ(s.LatenessPercentile(0.99), 0.0);
  s.SetAsFastAsPossible(false, 200.0);
  EXPECT_NEAR(s.NextTickAt(), 200.0, kEps);
}

TEST(Scheduler, RateChangeRestartsTheGrid) {
  Scheduler s(100.0, 1.0, false, false, 0.0);
  s.BeginTick(0.0);
  s.SetRate(50.0, 1.0);
  EXPECT_NEAR(s.NextTickAt(), 1.0, kEps);
  EXPECT_NEAR(s.BeginTick(1.0), 0.02, kEps);
  EXPECT_NEAR(s.NextTickAt(), 1.02, kEps);
  s.SetRtf(3.0);
  EXPECT_NEAR(s.dt(), 0.06, kEps);
}

TEST(Scheduler, LatencyPercentilesAndLoad) {
  Scheduler s(100.0, 1.0, false, false, 0.0);
  for (int k = 0; k < 100; ++k) {
    const double deadline = 0.01 * k;
    const double late = k < 98 ? 0.0001 : 0.004;  // two slow ticks in a hundred
    s.BeginTick(deadline + late);
    s.EndTick(deadline + late + 0.002);  // 2 ms of work per 10 ms tick
  }
  EXPECT_NEAR(s.LatenessPercentile(0.5), 0.0001, kEps);
  EXPECT_NEAR(s.LatenessPercentile(0.99), 0.004, kEps);
  EXPECT_NEAR(s.TakeLoad(1.0), 0.2, 1e-9);
}

TEST(Scheduler, LockstepTicksOnlyOnStepsAndSynchronousWheneverRunning) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  Scheduler s(100.0, 1.0, false, false, 0.0);
  s.SetMode(protocol::TimeMode::kLockstep, 0.0);
  EXPECT_TRUE(s.gated());
  EXPECT_EQ(s.mode(), protocol::TimeMode::kLockstep);
  EXPECT_EQ(s.NextTickAt(), kInf);  // no wall deadlines
  s.AddSteps(2);
  EXPECT_EQ(s.NextTickAt(), -kInf);
  EXPECT_NEAR(s.BeginTick(50.0), 0.01, kEps);  // dt is still rtf / rate
  s.BeginTick(50.0);
  EXPECT_EQ(s.NextTickAt(), kInf);
  EXPECT_EQ(s.missed_ticks(), 0u);  // however long the wall wait

  // A resume (harmless in real time) keeps lockstep steps: they are its only ticks.
  s.AddSteps(3);
  s.Resume(55.0);
  EXPECT_EQ(s.pending_steps(), 3u);
  EXPECT_EQ(s.NextTickAt(), -kInf);
  for (int i = 0; i < 3; ++i) s.BeginTick(55.0);

  s.SetMode(protocol::TimeMode::kSynchronous, 60.0);
  EXPECT_EQ(s.NextTickAt(), -kInf);  // due; the loop also waits for the barrier
  s.Pause();
  EXPECT_EQ(s.NextTickAt(), kInf);
  s.Resume(61.0);

  // Back to real time: the deadline grid starts at the switch, nothing counts as missed.
  s.SetMode(protocol::TimeMode::kRealtime, 70.0);
  EXPECT_FALSE(s.gated());
  EXPECT_NEAR(s.NextTickAt(), 70.0, kEps);
  s.BeginTick(70.0);
  EXPECT_EQ(s.missed_ticks(), 0u);
  EXPECT_NEAR(s.NextTickAt(), 70.01, kEps);
  s.SetMode(protocol::TimeMode::kAsFastAsPossible, 71.0);
  EXPECT_EQ(s.mode(), protocol::TimeMode::kAsFastAsPossible);
  s.SetMode(protocol::TimeMode::kKeep, 72.0);
  EXPECT_EQ(s.mode(), protocol::TimeMode::kAsFastAsPossible);
}

TEST(Scheduler, StepsLeftWhenAGatedWorldGoesBackToRealTimeAreTakenByTheNextTicks) {
  Scheduler s(100.0, 1.0, false, false, 0.0);
  s.SetMode(protocol::TimeMode::kLockstep, 0.0);
  s.AddSteps(3);
  s.SetMode(protocol::TimeMode::kRealtime, 1.0);
  s.BeginTick(1.0);
  s.BeginTick(1.01);
  s.BeginTick(1.02);
  EXPECT_EQ(s.pending_steps(), 0u);
}

}  // namespace
}  // namespace sleigh::server
