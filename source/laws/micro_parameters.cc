// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
#include <cfm/laws/micro_parameters.h>

namespace cfm::laws
{
  MicroParameters micro_parameters(const RockProperties &rock,
                                   const PlaneState      plane,
                                   const double          beta)
  {
    const double E  = rock.youngs_modulus;
    const double nu = rock.poissons_ratio;
    const double G  = E / (2.0 * (1.0 + nu));
    // Eq 5-31: plane strain divides both stiffnesses by (1 - nu^2); Eq 5-27 uses
    // E_bar = E/(1 - nu^2), which multiplies G_f by the same factor.
    const double plane_factor = plane == PlaneState::strain ? 1.0 - nu * nu : 1.0;
    MicroParameters m;
    m.normal_stiffness = 3.0 * beta * E * E * rock.tensile_strength /
                         (rock.mode_I_toughness * rock.mode_I_toughness) / plane_factor;
    m.shear_stiffness = 3.0 * beta * G * E * rock.tensile_strength /
                        (rock.mode_II_toughness * rock.mode_II_toughness) / plane_factor;
    m.mode_I_energy  = rock.mode_I_toughness * rock.mode_I_toughness / E * plane_factor;
    m.mode_II_energy = rock.mode_II_toughness * rock.mode_II_toughness / E * plane_factor;
    m.fracture_energy = m.mode_I_energy + m.mode_II_energy;
    m.thickness_I     = m.mode_I_energy / (3.0 * beta * rock.tensile_strength);
    m.thickness_II    = m.mode_II_energy / (3.0 * beta * rock.tensile_strength);
    return m;
  }
} // namespace cfm::laws
