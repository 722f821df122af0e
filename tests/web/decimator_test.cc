// sleigh-web's decimator: the newest state per instance once per frame, the plot history by
// simulated time (spacing, window, a clock that goes back), u and omega found by name, killed
// instances forgotten; the frame pacer's rate without bursts.
#include "decimator.h"

#include <gtest/gtest.h>

#include <cmath>

namespace sleigh::web {
namespace {

protocol::State StateAt(const std::string& id, double t, double u = 0.1, double omega = 0.2) {
  protocol::State s;
  s.id = id;
  s.t = t;
  s.seq = static_cast<uint64_t>(std::lround(t * 100));
  s.x = {1.0, 2.0, 0.5, u, omega};
  s.nq = 3;
  s.tau = 0.3;
  s.energy = 0.4;
  return s;
}

TEST(Decimator, AFrameHoldsTheNewestStateOfEachInstanceInIdOrder) {
  Decimator d;
  EXPECT_FALSE(d.changed());
  for (int k = 0; k < 5; ++k) {  // five ticks of two instances between two frames
    d.Offer(StateAt("b", 0.01 * k));
    d.Offer(StateAt("a", 0.01 * k));
  }
  EXPECT_TRUE(d.changed());
  const auto frame = d.Frame();
  ASSERT_EQ(frame.size(), 2u);
  EXPECT_EQ(frame[0].id, "a");
  EXPECT_EQ(frame[1].id, "b");
  EXPECT_DOUBLE_EQ(frame[0].t, 0.04);
  EXPECT_FALSE(d.changed());  // a paused world: nothing new until the next state
}

TEST(Decimator, HistoryKeepsOneSamplePerSpacingOfSimulatedTime) {
  Decimator d({0.1, 60.0});
  for (int k = 0; k <= 100; ++k) d.Offer(StateAt("a", 0.01 * k));  // 1 s at 100 Hz
  const auto h = d.History("a");
  ASSERT_EQ(h.size(), 11u);  // t = 0, 0.1, ..., 1.0
  for (size_t i = 0; i < h.size(); ++i) EXPECT_NEAR(h[i].t, 0.1 * static_cast<double>(i), 1e-12);
  EXPECT_EQ(d.History("a", 0.55).size(), 5u);  // after a time: the browser's increment
  EXPECT_TRUE(d.History("nobody").empty());
}

TEST(Decimator, HistoryHoldsTheLastWindowOnly) {
  Decimator d({0.5, 10.0});
  for (int k = 0; k <= 600; ++k) d.Offer(StateAt("a", 0.1 * k));  // 60 s
  const auto h = d.History("a");
  ASSERT_FALSE(h.empty());
  EXPECT_NEAR(h.back().t, 60.0, 1e-9);
  EXPECT_GE(h.front().t, 50.0 - 1e-9);
  EXPECT_LE(h.size(), 21u);
  // Sparse samples (a fast simulation seen at the display rate) still cover only the window.
  Decimator sparse({0.1, 60.0});
  for (int k = 0; k < 50; ++k) sparse.Offer(StateAt("a", 25.0 * k));
  EXPECT_EQ(sparse.History("a").size(), 3u);  // 1175, 1200, 1225: within 60 s of the newest
}

TEST(Decimator, ATimeThatGoesBackStartsTheHistoryAgain) {
  Decimator d({0.1, 60.0});
  for (int k = 0; k <= 20; ++k) d.Offer(StateAt("a", 0.1 * k));
  d.Offer(StateAt("a", 0.5));  // a replay that looped
  const auto h = d.History("a");
  ASSERT_EQ(h.size(), 1u);
  EXPECT_DOUBLE_EQ(h[0].t, 0.5);
}

TEST(Decimator, PlotSamplesTakeUAndOmegaByNameAndTheNewestControllerErrors) {
  Decimator d;
  protocol::State s = StateAt("rotor", 0.0);
  s.x = {0, 0, 0, 0.7 /* delta */, 0.11 /* u */, 0.22 /* Omega */, 0.33 /* omega */};
  s.nq = 4;
  d.SetVelocityNames("rotor", {"u", "Omega", "omega"});
  d.Offer(s);
  auto h = d.History("rotor");
  ASSERT_EQ(h.size(), 1u);
  EXPECT_DOUBLE_EQ(h[0].u, 0.11);
  EXPECT_DOUBLE_EQ(h[0].omega, 0.33);         // the body's yaw rate, not the rotor's Omega
  EXPECT_TRUE(std::isnan(h[0].speed_error));  // no controller yet

  protocol::ControllerReport r;
  r.id = "rotor";
  r.status.speed_error = -0.05;
  r.status.cross_track = 0.4;
  d.Offer(r);
  s.t = 1.0;
  d.Offer(s);
  h = d.History("rotor");
  ASSERT_EQ(h.size(), 2u);
  EXPECT_DOUBLE_EQ(h[1].speed_error, -0.05);
  EXPECT_DOUBLE_EQ(h[1].cross_track, 0.4);
  ASSERT_TRUE(d.Controller("rotor"));
  EXPECT_FALSE(d.Controller("nobody"));
}

TEST(Decimator, OmegaFallsBackToTheFirstLinkAndThenToNone) {
  EXPECT_EQ(PlotColumnsOf({"u", "omega"}).omega, 1u);
  EXPECT_EQ(PlotColumnsOf({"u", "omega1", "omega2"}).omega, 1u);
  EXPECT_EQ(PlotColumnsOf({"u", "Omega", "omega"}).omega, 2u);
  EXPECT_FALSE(PlotColumnsOf({"u"}).omega);
  Decimator d;
  d.SetVelocityNames("one", {"u"});
  d.Offer(StateAt("one", 0.0));
  EXPECT_TRUE(std::isnan(d.History("one")[0].omega));
}

TEST(Decimator, RetainForgetsKilledInstances) {
  Decimator d;
  d.Offer(StateAt("a", 0.0));
  d.Offer(StateAt("b", 0.0));
  d.Retain({"b"});
  const auto frame = d.Frame();
  ASSERT_EQ(frame.size(), 1u);
  EXPECT_EQ(frame[0].id, "b");
  EXPECT_TRUE(d.History("a").empty());
}

TEST(FramePacer, AtMostOneFramePerPeriodAndNoBurstAfterAStall) {
  FramePacer p(0.1);
  int due = 0;
  for (int ms = 0; ms < 1000; ++ms) due += p.Due(ms / 1000.0);  // polled every millisecond
  EXPECT_EQ(due, 10);
  EXPECT_TRUE(p.Due(5.0));   // after a 4 s stall: one frame ...
  EXPECT_FALSE(p.Due(5.0));  // ... not forty
  EXPECT_FALSE(p.Due(5.05));
  EXPECT_TRUE(p.Due(5.1));
}

}  // namespace
}  // namespace sleigh::web
