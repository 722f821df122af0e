// The JSON form of a fleet checkpoint (sleigh/server/checkpoint.h), format version 1:
//
//   {"format": "sleigh-checkpoint", "version": 1, "server": "lab", "tick": 1234, "sim_time": 12.34,
//    "pace": {"rate_hz": 100, "rtf": 1, "time_mode": "realtime", "paused": false},
//    "instances": [
//      {"id": "v1", "model": "viscous", "params": {"c": 1, ...},
//       "torque_limit": 100, "command_timeout": 0,
//       "integrator": {"rtol": 1e-8, "atol": 1e-10, "method": "adams", "max_steps": 100000,
//       "max_step": 0}, "spawned_at": 0, "x0": [...], "t": 12.34, "x": [...], "mode":
//       "speed_heading", "held_torque": 0, "torque_source": "request", "goal": {"kind":
//       "speed_heading", "speed": 0.3, "heading": null, "Omega": 1, "law": "proportional", "gain":
//       null}, "plan_t0": 0, "restarted_at": null, "status": "running", "fault_reason": ""}]}
//
// Numbers are written in the shortest form that reads back to the same double, so a state
// round-trips exactly. null is an unset goal field (control::kUnset) or no restart. Goals by
// kind: periodic {"torque": T}; speed_heading {speed, heading, Omega, law, gain}; path {"path":
// {"type": "line", x0, y0, direction} | {"type": "circle", cx, cy, radius, clockwise} |
// {"type": "waypoints", "points": [[x, y], ...]}, speed, lookahead, Omega, gain, end: "stop" |
// "hold"}; well {well, Kp, Kd, tolerance, rate_tolerance, "resume": T}; none {}; where T is
// {A, Omega, tau0, phi, wave: "sin" | "cos"}. Every key is required and unknown keys are errors:
// the file is written by sleighd, so anything else means damage, and a damaged checkpoint is
// refused whole (CheckpointError naming the field), never restored in part. A version newer than
// kFormatVersion is refused with what to do; an older one would be read by its own branch here.
#pragma once

#include <string>

#include "sleigh/server/checkpoint.h"

namespace sleigh::server {

std::string EncodeCheckpoint(const FleetCheckpoint& checkpoint);
// Throws CheckpointError "<field>: <why>".
FleetCheckpoint DecodeCheckpoint(const std::string& text);

}  // namespace sleigh::server
