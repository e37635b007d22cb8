// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// Closed-form CFM micro-parameters from macroscopic rock properties (thesis Ch. 5).
#pragma once

namespace cfm::laws
{
  enum class PlaneState
  {
    stress,
    strain
  };

  struct RockProperties
  {
    double youngs_modulus;         ///< E [Pa]
    double poissons_ratio;         ///< nu [-]
    double tensile_strength;       ///< sigma_t [Pa]
    double mode_I_toughness;       ///< K_IC [Pa sqrt(m)]
    double mode_II_toughness;      ///< K_IIC [Pa sqrt(m)]
  };

  struct MicroParameters
  {
    double normal_stiffness; ///< k_t [Pa/m]
    double shear_stiffness;  ///< k_s [Pa/m]
    double fracture_energy;  ///< G_f = G_I + G_II, mixed mode [J/m^2] (Eq 5-27)
    double mode_I_energy;    ///< G_I = K_IC^2 / E_bar [J/m^2]
    double mode_II_energy;   ///< G_II = K_IIC^2 / E_bar [J/m^2]
    /// Cohesive-zone thickness w = G/(3 beta sigma_t) (Eq 5-25) of each mode: k_t =
    /// E/w_I, k_s = G/w_II (Eq 5-12) [m].
    double thickness_I;
    double thickness_II;
  };

  /// Eq 5-30 (plane stress) / 5-31 (plane strain): k_t = 3 beta E^2 sigma_t / K_IC^2,
  /// k_s = 3 beta G E sigma_t / K_IIC^2, divided by (1-nu^2) in plane strain;
  /// G_f = (K_IC^2 + K_IIC^2)/E_bar (Eq 5-27). beta = 0.25 (Table 5-2).
  MicroParameters micro_parameters(const RockProperties &rock,
                                   PlaneState            plane,
                                   double                beta = 0.25);
} // namespace cfm::laws
