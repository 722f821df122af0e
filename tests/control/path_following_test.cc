// Fig. 4.2: vector pursuit on a line and a circle with m = b = I = c = 1, K = -1, v_d = 0.2.
#include <gtest/gtest.h>

#include <cmath>

#include "sleigh/control/path_follower.h"
#include "sleigh/models/model.h"
#include "sleigh/sim/closed_loop.h"

namespace sleigh {
namespace {

constexpr double kPi = 3.14159265358979323846;
const models::ViscousParams kFig42{1.0, 1.0, 1.0, 1.0};

struct TrackRun {
  control::ControllerStatus status;
  double max_torque = 0.0;
  double chord_min = 1e9, chord_max = -1e9;  // (4.8) at different period starts, after settling
};

TrackRun Track(const control::PathGoal& goal, control::PathFollowerOptions options,
               std::vector<double> x0, double t_end) {
  const auto model = models::MakeModel("viscous", {{"m", 1.0}, {"I", 1.0}, {"b", 1.0}, {"c", 1.0}});
  control::PathFollower follower(kFig42, goal, 0.0, options);
  TrackRun run;
  // (4.8) depends on where the period starts: chords over [t, t + T] for t across a late period.
  const double T = 2.0 * kPi;
  std::vector<std::pair<double, double>> late;
  const auto r = sim::RunClosedLoop(*model, follower, x0, 0.0, t_end, {},
                                    [&](double t, const double* x, double tau) {
                                      run.max_torque = std::max(run.max_torque, std::abs(tau));
                                      if (t >= t_end - 2.0 * T) late.emplace_back(x[0], x[1]);
                                    });
  EXPECT_TRUE(r.ok()) << r.reason;
  const size_t per_period = static_cast<size_t>(std::round(T / 0.01));
  for (size_t i = 0; i + per_period < late.size(); i += 10) {
    const double chord = std::hypot(late[i + per_period].first - late[i].first,
                                    late[i + per_period].second - late[i].second) /
                         T;
    run.chord_min = std::min(run.chord_min, chord);
    run.chord_max = std::max(run.chord_max, chord);
  }
  run.status = follower.Status();
  return run;
}

control::PathGoal Line() {  // x = 3, travelled in +y (the text's theta_r = pi/2)
  control::PathGoal g;
  g.path = control::LinePath{3.0, 0.0, kPi / 2.0};
  g.speed = 0.2;
  g.lookahead = 2.0;
  g.gain = -1.0;
  return g;
}
control::PathGoal Circle() {  // R = 10 about the origin, counter-clockwise
  control::PathGoal g;
  g.path = control::CirclePath{0.0, 0.0, 10.0, false};
  g.speed = 0.2;
  g.lookahead = 1.5;
  g.gain = -1.0;
  return g;
}
double Value(const control::ControllerStatus& s, const std::string& name) {
  for (const auto& [k, v] : s.plan)
    if (k == name) return v;
  return NAN;
}

// The plan without the outer loop (what the text does), from 3 m off the line at rest.
// Measured: e_v = +0.32 %, mean cross-track < 1e-4 m, |tau| <= 1.69. Bounds with margin.
TEST(PathFollowing, Fig42LineConvergesFromAnOffsetStart) {
  control::PathFollowerOptions open;
  open.loop.enabled = false;
  const TrackRun run = Track(Line(), open, {0.0, 0.0, kPi / 2.0, 0.0, 0.0}, 300.0);
  EXPECT_LT(std::abs(run.status.speed_error), 0.01);
  EXPECT_LT(std::abs(run.status.cross_track), 0.01);
  EXPECT_LT(run.max_torque, 2.0);  // bounded input (Fig. 4.3)
  // On a line the sleigh's chord per period does not depend on the phase.
  EXPECT_NEAR(run.chord_max / run.chord_min, 1.0, 1e-3);
}

// The literal text plan ((4.7)'s phase convention) needs tau0 = 0.54 on the line and settles
// 1.2 m beside it; we keep it as an option and document it (path_follower.h).
TEST(PathFollowing, TextPhaseConventionBiasesTheLine) {
  control::PathFollowerOptions text;
  text.plan = control::PlanKind::kDissertation;
  text.loop.enabled = false;
  const TrackRun run = Track(Line(), text, {0.0, 0.0, kPi / 2.0, 0.0, 0.0}, 300.0);
  EXPECT_GT(std::abs(run.status.cross_track), 1.0);
}

// Circle, open plan: measured by the phase-independent speed the sleigh runs 6.2 % slow on a
// mean radius 0.28 % large; the chord per period (4.8) varies by several percent with the phase.
TEST(PathFollowing, Fig42CircleOpenPlan) {
  control::PathFollowerOptions open;
  open.loop.enabled = false;
  const TrackRun run = Track(Circle(), open, {10.0, 0.0, kPi / 2.0, 0.0, 0.0}, 400.0);
  EXPECT_LT(std::abs(run.status.speed_error), 0.08);
  EXPECT_LT(std::abs(Value(run.status, "mean_radius") / 10.0 - 1.0), 0.01);
  EXPECT_LT(run.max_torque, 2.0);
  EXPECT_GT(run.chord_max / run.chord_min - 1.0, 0.02) << run.chord_min << " " << run.chord_max;
  // The text's own plan tracks a noticeably smaller circle (it reports "slightly smaller").
  control::PathFollowerOptions text;
  text.plan = control::PlanKind::kDissertation;
  text.loop.enabled = false;
  const TrackRun literal = Track(Circle(), text, {10.0, 0.0, kPi / 2.0, 0.0, 0.0}, 400.0);
  EXPECT_LT(Value(literal.status, "mean_radius"), 9.5);
}

// Beat the dissertation: the outer loop corrects the commanded speed and the pursued radius
// once per period. Measured: |e_v| < 1e-4, |radius error| < 1e-4 after 20 periods.
TEST(PathFollowing, OuterLoopTracksTheCircleWithinOnePercent) {
  const TrackRun run = Track(Circle(), {}, {10.0, 0.0, kPi / 2.0, 0.0, 0.0}, 400.0);
  EXPECT_LT(std::abs(run.status.speed_error), 0.01);
  EXPECT_LT(std::abs(Value(run.status, "mean_radius") / 10.0 - 1.0), 0.01);
  EXPECT_TRUE(run.status.converged);
  EXPECT_LT(run.max_torque, 2.0);
}

TEST(PathFollowing, WaypointsEndStopsThePropulsion) {
  control::PathGoal g;
  g.path = control::WaypointPath{{{0.0, 0.0}, {10.0, 0.0}, {10.0, 10.0}}};
  g.speed = 0.3;
  g.lookahead = 2.0;
  g.end = control::PathEnd::kStop;
  const auto model = models::MakeModel("viscous", {{"m", 1.0}, {"I", 1.0}, {"b", 1.0}, {"c", 1.0}});
  control::PathFollower follower(kFig42, g, 0.0);
  double worst_lateral = 0.0, t_finished = NAN;
  std::vector<double> end(5);
  const auto r = sim::RunClosedLoop(
      *model, follower, {0.0, 0.5, 0.0, 0.0, 0.0}, 0.0, 250.0, {},
      [&](double t, const double* x, double tau) {
        if (follower.Status().finished && std::isnan(t_finished)) t_finished = t;
        if (follower.Status().finished) {
          EXPECT_NEAR(tau, -2.0 * x[4], 1e-12);  // propulsion off, spin damped: tau = -alpha omega
        }
        // distance to the polyline: the two segments
        const double d1 = x[0] <= 10.0 ? std::abs(x[1]) : std::hypot(x[0] - 10.0, x[1]);
        const double d2 = x[1] >= 0.0 ? std::abs(x[0] - 10.0) : std::hypot(x[0] - 10.0, x[1]);
        if (t > 40.0 && std::isnan(t_finished))
          worst_lateral = std::max(worst_lateral, std::min(d1, d2));
        std::copy(x, x + 5, end.begin());
      });
  ASSERT_TRUE(r.ok());
  ASSERT_FALSE(std::isnan(t_finished)) << "never reached the end";
  // Measured: within 1.3 m of the polyline while following (the corner is cut by the look-ahead).
  EXPECT_LT(worst_lateral, 1.6);
  EXPECT_NEAR(end[0], 10.0, 2.0);
  EXPECT_GT(end[1], 8.0);
  EXPECT_LT(std::abs(end[3]), 0.05);  // coasted to rest
  EXPECT_LT(std::abs(end[4]), 1e-3);
}

TEST(PathFollowing, RejectsBadGoals) {
  control::PathGoal g = Circle();
  std::get<control::CirclePath>(g.path).radius = 0.0;
  EXPECT_THROW(control::PathFollower(kFig42, g, 0.0), models::ParameterError);
  g = Line();
  g.speed = -0.2;
  EXPECT_THROW(control::Validate(control::Goal{g}), models::ParameterError);
  g = Line();
  g.path = control::WaypointPath{};
  EXPECT_THROW(control::Validate(control::Goal{g}), models::ParameterError);
  g.path = control::WaypointPath{{{0.0, 0.0}, {NAN, 1.0}}};
  EXPECT_THROW(control::Validate(control::Goal{g}), models::ParameterError);
  g = Line();
  g.speed = 50.0;  // far beyond the efficient branch of this sleigh
  EXPECT_THROW(control::PathFollower(kFig42, g, 0.0), models::ParameterError);
}

}  // namespace
}  // namespace sleigh
