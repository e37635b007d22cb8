// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// The law tests' interface: Augig granite's Table 6-7 (BTS column).
#pragma once

#include <cfm/laws/cfm_law.h>

#include <cmath>

namespace cfm::test
{
  /// k_t 1.95e6 MPa/mm, k_s 1.98e5 MPa/mm, t_c 24.15 MPa, c_c 74.57 MPa, phi_c 48.76
  /// deg, G_f 436 J/m^2: k_s = 0.1 k_t, c_c = 3.1 t_c, where the thesis's law as
  /// printed is not conservative.
  inline laws::CfmLawParameters granite_law(const bool potential = false)
  {
    laws::CfmLawParameters p{};
    p.normal_stiffness     = 1.95e15;
    p.shear_stiffness      = 1.98e14;
    p.tensile_strength     = 24.15e6;
    p.cohesion             = 74.57e6;
    p.friction_angle       = 48.76 * M_PI / 180;
    p.ultimate_opening     = laws::ultimate_opening_from_fracture_energy(436, 24.15e6, 1.95e15);
    p.mixed_mode_potential = potential;
    p.finalize();
    return p;
  }
} // namespace cfm::test
