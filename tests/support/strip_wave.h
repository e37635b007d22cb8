// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// The d'Alembert wave of a strip with nu = 0 driven at its left end by a smooth
// velocity ramp (wave_test.cc, probes_test.cc): before the wave reaches the far
// end u(x, t) = U(t - x/c), U(tau) the integral of the prescribed velocity V.
#pragma once

#include <cmath>

namespace cfm::test::strip_wave
{
  constexpr double E = 25.8e9, rho = 2650, L = 1.0, H = 0.05, v0 = 0.1;
  inline const double c  = std::sqrt(E / rho);
  inline const double tr = 0.1 * L / c; // ramp time: the front is 0.1 m long

  /// Displacement of the driven end.
  inline double U(const double tau)
  {
    if (tau <= 0)
      return 0;
    if (tau < tr)
      return v0 * (0.5 * tau - tr / (2 * M_PI) * std::sin(M_PI * tau / tr));
    return v0 * (tau - 0.5 * tr);
  }
  /// Its velocity.
  inline double V(const double tau)
  {
    return tau <= 0 ? 0 : tau < tr ? v0 * 0.5 * (1 - std::cos(M_PI * tau / tr)) : v0;
  }
} // namespace cfm::test::strip_wave
