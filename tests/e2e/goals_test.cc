// Server-side goals and an external controller process, measured by this test from the states
// it receives (control::PeriodMeter: the period-averaged speed, the same measure the
// controllers report, computed here independently of the server).
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "e2e_support.h"
#include "sleigh/control/period_meter.h"

namespace sleigh::testing {
namespace {

using namespace std::chrono_literals;
constexpr double kPi = 3.14159265358979323846;
constexpr double kPeriod = 2.0 * kPi;  // [s] forcing period at Omega = 1

struct Track {
  control::PeriodMeter meter;
  double last_t = -1.0;
  std::vector<std::pair<double, double>> late;  // positions in the last two periods
};

// Feeds the states of `ids` into period meters until every one has reached sim time t_end.
std::map<std::string, Track> Measure(client::StateStream& states,
                                     const std::vector<std::string>& ids, double t_end,
                                     std::chrono::seconds limit) {
  std::map<std::string, Track> tracks;
  const auto end = std::chrono::steady_clock::now() + limit;
  auto done = [&] {
    for (const auto& id : ids)
      if (tracks.count(id) == 0 || tracks[id].last_t < t_end) return false;
    return true;
  };
  while (!done() && std::chrono::steady_clock::now() < end) {
    auto s = states.Next(100ms);
    if (!s) continue;
    auto it = tracks.find(s->id);
    if (it == tracks.end())
      it = tracks.emplace(s->id, Track{control::PeriodMeter(s->t, kPeriod), -1.0, {}}).first;
    Track& tr = it->second;
    if (s->t <= tr.last_t) continue;
    tr.meter.Add(s->t, s->x[0], s->x[1], s->x[2]);
    tr.last_t = s->t;
    if (s->t >= t_end - 2.0 * kPeriod) tr.late.emplace_back(s->x[0], s->x[1]);
  }
  return tracks;
}

// The server-side speed goal reaches v_bar within the harmonic-balance tests' tolerance (1 %);
// the external controller process, same law through sleigh/torque, reaches the same v_bar
// within 3 % (a few percent: it holds its torque per tick instead of evaluating it inside
// the right-hand side). Real time at rtf 10: 200 s of simulated time in 20 s.
TEST(Goals, ServerSpeedGoalAndExternalControllerReachTheSameSpeed) {
  Sleighd server(R"({"name": "e2e", "rtf": 10, "paused": true, "fleet": [
    {"id": "served", "model": "viscous", "goal": "speed:v=0.2"},
    {"id": "external", "model": "viscous"}]})");
  client::Client client(TestClientOptions());
  auto states = client.SubscribeState("", 64);
  Process controller({Bin("sleigh-speed-controller"), "--domain", std::to_string(TestDomain()),
                      "--id", "external", "--goal", "speed:v=0.2", "--report", "5"});
  ASSERT_EQ(Ctl({"resume"}).status, 0);
  auto tracks = Measure(*states, {"served", "external"}, 200.0, 60s);
  ASSERT_TRUE(controller.running()) << controller.err();
  const double served = tracks["served"].meter.Speed();
  const double external = tracks["external"].meter.Speed();
  EXPECT_LT(std::abs(served / 0.2 - 1.0), 0.01) << served;
  EXPECT_LT(std::abs(external / served - 1.0), 0.03) << external << " vs " << served;
  EXPECT_GE(tracks["external"].last_t, 200.0) << "the external instance did not get to 200 s";
  EXPECT_EQ(client.Info("external", 1s)->mode, client::ControlMode::kExternal);
  EXPECT_EQ(client.Info("served", 1s)->mode, client::ControlMode::kSpeedHeading);
}

// A path goal tracks Fig. 4.2's circle of radius 10: after 400 s the mean radius of the last
// two periods is within 1 % of 10 m and the speed within 1 % of 0.2 m/s (the tolerances of the
// offline path-following tests). As fast as possible, every 10th state published.
TEST(Goals, PathGoalTracksACircle) {
  Sleighd server(
      R"({"name": "e2e", "as_fast_as_possible": true, "paused": true, "state_decimation": 10, "fleet": [
    {"id": "circler", "model": "viscous", "params": {"m": 1, "I": 1, "b": 1, "c": 1},
     "init": {"x": 10, "theta": 1.5707963267948966}, "goal": "path:circle:0,0,10"}]})");
  client::Client client(TestClientOptions());
  auto states = client.SubscribeState("circler", 256);
  ASSERT_EQ(Ctl({"resume"}).status, 0);
  auto tracks = Measure(*states, {"circler"}, 400.0, 120s);
  ASSERT_GE(tracks["circler"].last_t, 400.0);
  const Track& tr = tracks["circler"];
  ASSERT_GT(tr.late.size(), 50u);
  double radius = 0.0;
  for (const auto& [x, y] : tr.late) radius += std::hypot(x, y);
  radius /= static_cast<double>(tr.late.size());
  EXPECT_LT(std::abs(radius / 10.0 - 1.0), 0.01) << radius;
  EXPECT_LT(std::abs(tr.meter.Speed() / 0.2 - 1.0), 0.01) << tr.meter.Speed();
  ASSERT_EQ(Ctl({"pause"}).status, 0);
}

}  // namespace
}  // namespace sleigh::testing
