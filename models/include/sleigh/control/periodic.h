// Periodic open-loop torque, the input of Ch. 3 and Ch. 4:
//   tau(t) = tau0 + A sin(Omega t + phi)   (Ch. 3, (3.12) without the heading term)
//   tau(t) = tau0 + A cos(Omega t + phi)   (Ch. 4, (4.4) without the heading term)
#pragma once

#include <cmath>

#include "sleigh/models/params.h"

namespace sleigh::control {

enum class Wave { kSin, kCos };

struct PeriodicTorque {
  double A = 0.0;      // [N m] amplitude
  double Omega = 1.0;  // [rad/s] angular frequency
  double tau0 = 0.0;   // [N m] constant offset
  double phi = 0.0;    // [rad] phase
  Wave wave = Wave::kSin;

  double operator()(double t) const {
    const double arg = Omega * t + phi;
    return tau0 + A * (wave == Wave::kSin ? std::sin(arg) : std::cos(arg));
  }
};

// Throws models::ParameterError naming the field.
inline void Validate(const PeriodicTorque& p) {
  models::RequireFinite("A", p.A);
  models::RequirePositive("Omega", p.Omega);
  models::RequireFinite("tau0", p.tau0);
  models::RequireFinite("phi", p.phi);
}

}  // namespace sleigh::control
