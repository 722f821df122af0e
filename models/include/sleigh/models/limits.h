// The ranges a sleigh server accepts, for everything a user sets: the envelope of every model
// parameter and state entry, the goal fields, an instance's limits and tolerances, and the
// world's rate. One table: `sleighctl models` and `sleigh-analyze models` print it ("limits",
// and a "range" on every parameter and state entry); the server refuses a value outside it with
// a typed error (INVALID_PARAMETER, INVALID_STATE, INVALID_GOAL) and changes nothing.
//
// Why these numbers (every value is in SI units):
//  * |parameter|, |state entry| <= 1e6: six orders above the dissertation's values (order 1).
//    Beyond it a model's accelerations leave what CVODE's tolerances resolve in a tick (init
//    u=1e300 faulted at once with CV_ILL_INPUT; m=1e300 divides to zero). A model's own Validate
//    adds its sign rules (a mass > 0) inside the envelope.
//  * Omega <= 1000 rad/s: a period of 6.3 ms, resolved by CVODE in some tens of steps; a goal
//    of Omega = 1e300 asked for more steps than any tick can take (the work budget below).
//  * a tick: dt = rtf / rate_hz <= 1 s simulated; rate_hz in [1, 10000] Hz. A rate of 1e-300 Hz
//    made one tick 1e300 s long (every instance faulted, simulated time stuck at 1e300), rtf 1e6
//    at 100 Hz a tick of 1e4 s. Faster than rtf = rate_hz x 1 s: as fast as possible (--afap)
//    runs the same 1 s ticks back to back, as fast as the machine steps them.
//  * max_steps: CVODE's internal steps allowed in one tick for one instance, the per-instance
//    work budget; an instance that needs more goes to FAULT (CV_TOO_MUCH_WORK) instead of holding
//    up the others (default 5000; one Adams step of the slowest model costs ~1-4 us here, so a
//    tick's budget is at most ~20 ms, where 100000 let one instance take seconds).
#pragma once

#include <string>

#include "sleigh/models/params.h"

namespace sleigh::models {

// A closed range [min, max], or (min, max] when min_exclusive.
struct Limit {
  const char* name;
  const char* unit;
  double min;
  double max;
  bool min_exclusive;
  const char* description;
};

inline constexpr double kMaxMagnitude = 1e6;  // |parameter|, |state entry|, in SI units

// Goal fields (control/goal.h).
inline constexpr Limit kGoalOmega{"Omega", "rad/s", 0.0,
                                  1000.0,  true,    "forcing frequency of every goal"};
inline constexpr Limit kGoalSpeed{"speed", "m/s", 0.0,
                                  100.0,   true,  "average speed v of speed and path goals"};
inline constexpr Limit kGoalTorque{"A, tau0",      "N m",
                                   -kMaxMagnitude, kMaxMagnitude,
                                   false,          "amplitude and offset of a periodic torque"};
inline constexpr Limit kGoalMagnitude{
    "heading, gain, phi, path coordinates, lookahead, Kp, Kd, tolerances",
    "SI",
    -kMaxMagnitude,
    kMaxMagnitude,
    false,
    "every other goal field (positive ones > 0)"};
// An instance's limits and tolerances (spawn options, the config's defaults and fleet entries).
inline constexpr Limit kTorqueLimit{
    "torque_limit", "N m", 0.0,
    kMaxMagnitude,  true,  "external commands above it are refused, controllers saturated"};
inline constexpr Limit kCommandTimeout{"command_timeout", "s", 0.0, 86400.0, false, "0 = off"};
inline constexpr Limit kRtol{"rtol", "1", 1e-12, 0.1, false, "CVODE relative tolerance"};
inline constexpr Limit kAtol{"atol", "1", 1e-15, 1.0, false, "CVODE absolute tolerance"};
inline constexpr Limit kMaxSteps{
    "max_steps", "1",   1.0,
    100000.0,    false, "CVODE steps one instance may take in one tick (its work budget)"};
inline constexpr long kDefaultMaxSteps = 5000;
// The world's time.
inline constexpr Limit kRateHz{"rate_hz", "1/s", 1.0, 10000.0, false, "wall tick rate"};
inline constexpr Limit kRtf{"rtf",   "1",   1e-3,
                            10000.0, false, "real-time factor; also dt = rtf / rate_hz <= 1 s"};
inline constexpr double kMaxTickSeconds = 1.0;  // [s] simulated time in one tick, rtf / rate_hz

// Every row above, in the order `models` prints them.
inline constexpr const Limit* kLimits[] = {
    &kGoalOmega, &kGoalSpeed, &kGoalTorque, &kGoalMagnitude, &kTorqueLimit, &kCommandTimeout,
    &kRtol,      &kAtol,      &kMaxSteps,   &kRateHz,        &kRtf};

// "(0, 1000]" or "[1, 10000]".
inline std::string RangeText(const Limit& limit) {
  return std::string(limit.min_exclusive ? "(" : "[") + FormatValue(limit.min) + ", " +
         FormatValue(limit.max) + "]";
}
inline bool Within(const Limit& limit, double value) {
  return std::isfinite(value) && (limit.min_exclusive ? value > limit.min : value >= limit.min) &&
         value <= limit.max;
}
// Throws ParameterError(name, "must be in (0, 1000], got 1e+300").
inline void RequireWithin(const std::string& name, const Limit& limit, double value) {
  if (!Within(limit, value))
    throw ParameterError(name, "must be in " + RangeText(limit) + ", got " + FormatValue(value));
}
// |value| <= kMaxMagnitude (and finite).
inline void RequireMagnitude(const std::string& name, double value) {
  if (!std::isfinite(value)) throw ParameterError(name, "must be finite");
  if (!(std::abs(value) <= kMaxMagnitude))
    throw ParameterError(name, "must be in [-1e+06, 1e+06], got " + FormatValue(value));
}

// Why `id` cannot name an instance, or "": 1..63 characters of A-Z a-z 0-9 _ . -, the first a
// letter, a digit or '_' ('-x' reads as an option on a command line, '.' and '..' as paths).
inline std::string IdError(const std::string& id) {
  auto allowed = [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
           c == '.' || c == '-';
  };
  bool ok = !id.empty() && id.size() <= 63 && id[0] != '-' && id[0] != '.';
  for (char c : id) ok = ok && allowed(c);
  if (ok) return "";
  const std::string shown = id.size() > 63 ? id.substr(0, 60) + "..." : id;
  return "'" + shown + "' must be 1..63 characters of A-Z a-z 0-9 _ . -, the first not '-' or '.'";
}

// Why the world cannot tick at rate_hz [1/s] with real-time factor rtf ("rate_hz: must be in
// [1, 10000], got 1e-300"), or "" when it can: each in its range and one tick at most
// kMaxTickSeconds of simulated time.
inline std::string RateError(double rate_hz, double rtf) {
  if (!Within(kRateHz, rate_hz))
    return "rate_hz: must be in " + RangeText(kRateHz) + " Hz, got " + FormatValue(rate_hz);
  // rtf's upper bound (10000) follows from the tick rule at 10000 Hz; the tick rule says more.
  if (!(std::isfinite(rtf) && rtf >= kRtf.min))
    return "rtf: must be in " + RangeText(kRtf) + ", got " + FormatValue(rtf);
  if (rtf / rate_hz > kMaxTickSeconds)
    return "rtf: " + FormatValue(rtf) + " at " + FormatValue(rate_hz) + " Hz makes a tick of " +
           FormatValue(rtf / rate_hz) + " s; a tick is at most " + FormatValue(kMaxTickSeconds) +
           " s (rtf <= " + FormatValue(rate_hz * kMaxTickSeconds) +
           " at this rate): raise --hz, or use --afap to run as fast as the fleet steps";
  return "";
}

}  // namespace sleigh::models
