// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// From a global jump to the interface frame and back (spec §2).
#pragma once

#include <cfm/laws/cfm_law.h>

namespace cfm::laws
{
  /// Force on face B of an interface point of tributary area `area` whose unit
  /// normal (from A to B) is (nx, ny) and tangent s = (-ny, nx), for the jump
  /// u_B - u_A = (jx, jy). Face A receives the opposite force.
  /// delta_n = jump.n (opening > 0), delta_s = jump.s (Eq 5-2 inputs).
  inline void interface_force(const CfmLawParameters &law,
                              const double nx, const double ny,
                              const double jx, const double jy,
                              const double area,
                              InterfaceHistory &history,
                              double &fx, double &fy,
                              double &delta_n, double &delta_s)
  {
    delta_n        = jx * nx + jy * ny;
    delta_s        = -jx * ny + jy * nx;
    const auto t   = evaluate(law, delta_n, delta_s, history);
    fx = -area * (t.normal * nx - t.shear * ny); // Eq 5-9, 5-10
    fy = -area * (t.normal * ny + t.shear * nx);
  }
} // namespace cfm::laws
