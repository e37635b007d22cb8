// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// The closed-form micro-parameters (Eq 5-27, 5-30, 5-31, 5-11) against the
// thesis's values. The thesis prints 3 significant digits: tolerance 0.5 % (half a
// unit in the last printed digit is 0.25-0.5 %).
#include <cfm/laws/cfm_law.h>
#include <cfm/laws/micro_parameters.h>

#include <gtest/gtest.h>

using namespace cfm::laws;

namespace
{
  constexpr double MPa_per_mm = 1e9; // Pa/m
  double           rel(double a, double b) { return std::abs(a - b) / std::abs(b); }

  // Augig granite, Table 6-1: E 25.8 GPa, nu 0.23, K_IC 1.5, K_IIC 3.0 MPa sqrt(m).
  RockProperties augig(double sigma_t) { return {25.8e9, 0.23, sigma_t, 1.5e6, 3.0e6}; }
} // namespace

TEST(MicroParameters, AugigGraniteStiffness)
{
  // Table 6-7 uses the rock's BTS 8.8 MPa as sigma_t in Eq 5-30/5-31.
  const auto bts  = micro_parameters(augig(8.8e6), PlaneState::stress);
  const auto comp = micro_parameters(augig(8.8e6), PlaneState::strain);
  EXPECT_LT(rel(bts.normal_stiffness, 1.95e6 * MPa_per_mm), 5e-3);
  EXPECT_LT(rel(comp.normal_stiffness, 2.06e6 * MPa_per_mm), 5e-3);
  EXPECT_LT(rel(bts.shear_stiffness, 1.98e5 * MPa_per_mm), 5e-3);
  EXPECT_LT(rel(comp.shear_stiffness, 2.10e5 * MPa_per_mm), 5e-3);
  // Eq 5-27: 436 J/m^2 (plane stress), 413 J/m^2 (plane strain).
  EXPECT_LT(rel(bts.fracture_energy, 436), 5e-3);
  EXPECT_LT(rel(comp.fracture_energy, 413), 5e-3);
}

TEST(MicroParameters, AugigGraniteUltimateOpening)
{
  // delta_ut 0.099 / 0.094 mm at t_c = 8.8 MPa (thesis, 2 digits: tolerance 1 %).
  const auto bts  = micro_parameters(augig(8.8e6), PlaneState::stress);
  const auto comp = micro_parameters(augig(8.8e6), PlaneState::strain);
  EXPECT_LT(rel(ultimate_opening_from_fracture_energy(bts.fracture_energy, 8.8e6, bts.normal_stiffness), 0.099e-3), 1e-2);
  EXPECT_LT(rel(ultimate_opening_from_fracture_energy(comp.fracture_energy, 8.8e6, comp.normal_stiffness), 0.094e-3), 1e-2);
}

TEST(MicroParameters, Pmma)
{
  // Chapter 8: E 3090 MPa, nu 0.35, sigma_t 75 MPa, K_IC 0.96, K_IIC 0.83 MPa sqrt(m).
  const auto m = micro_parameters({3.09e9, 0.35, 75e6, 0.96e6, 0.83e6}, PlaneState::stress);
  EXPECT_LT(rel(m.normal_stiffness, 5.83e5 * MPa_per_mm), 5e-3);
  EXPECT_LT(rel(m.shear_stiffness, 2.89e5 * MPa_per_mm), 5e-3);
}

TEST(MicroParameters, LaurentianGraniteUltimateOpening)
{
  // Table 9-2 (erratum: the unit is um): delta_ut = 3.805 um at t_c = 13.2 MPa,
  // G_f = 25.1 J/m^2, k_t = 3.63e7 MPa/mm. Eq 5-11 gives 3.8026 um; the thesis
  // rounds differently in the 4th digit, so the tolerance is 1e-3.
  const double d = ultimate_opening_from_fracture_energy(25.1, 13.2e6, 3.63e7 * MPa_per_mm);
  EXPECT_LT(rel(d, 3.805e-6), 1e-3);
}

TEST(MicroParameters, ThicknessGivesTheStiffnesses)
{
  // Eq 5-12 with Eq 5-25: k_t = E/w_I, k_s = G/w_II, w = G_mode/(3 beta sigma_t),
  // in both plane states (Eq 5-31's 1/(1 - nu^2) comes through E_bar in G).
  for (const auto plane : {PlaneState::stress, PlaneState::strain})
    {
      const auto   m = micro_parameters(augig(8.8e6), plane);
      const double E = 25.8e9, G = E / (2 * 1.23);
      EXPECT_LT(rel(E / m.thickness_I, m.normal_stiffness), 1e-12);
      EXPECT_LT(rel(G / m.thickness_II, m.shear_stiffness), 1e-12);
      EXPECT_LT(rel(m.mode_I_energy + m.mode_II_energy, m.fracture_energy), 1e-12);
    }
  // Granite, plane stress: G_I = 1.5^2 1e12 / 25.8e9 = 87.2 J/m^2, w_I = 13.2 um.
  const auto m = micro_parameters(augig(8.8e6), PlaneState::stress);
  EXPECT_LT(rel(m.mode_I_energy, 2.25e12 / 25.8e9), 1e-12);
  EXPECT_LT(rel(m.thickness_I, 2.25e12 / 25.8e9 / (0.75 * 8.8e6)), 1e-12);
}

TEST(MicroParameters, TransjuraneSandstone)
{
  // Table 6-9 prints K_IC = 0.7 MPa sqrt(m), but Table 6-14's k_t (0.731 / 0.803
  // TPa/mm) and 6.3.2's G_f = 87.1 J/m^2 both follow from K_IC = 0.67: with 0.7,
  // Eq 5-30 gives k_t 8.4 % lower (6.70e5) and Eq 5-27 G_f = 90.4 J/m^2. The thesis
  // computed with the unrounded toughness; prm/rocks/transjurane_sandstone.prm
  // uses 0.67. sigma_t is the rock's BTS 2.8 MPa as for Augig granite.
  const RockProperties rock{12.5e9, 0.30, 2.8e6, 0.67e6, 0.8e6};
  const auto           bts  = micro_parameters(rock, PlaneState::stress);
  const auto           comp = micro_parameters(rock, PlaneState::strain);
  EXPECT_LT(rel(bts.normal_stiffness, 7.31e5 * MPa_per_mm), 5e-3);
  EXPECT_LT(rel(comp.normal_stiffness, 8.03e5 * MPa_per_mm), 5e-3);
  EXPECT_LT(rel(bts.shear_stiffness, 1.97e5 * MPa_per_mm), 5e-3);
  EXPECT_LT(rel(comp.shear_stiffness, 2.17e5 * MPa_per_mm), 5e-3);
  EXPECT_LT(rel(bts.fracture_energy, 87.1), 5e-3);
  const double printed = micro_parameters({12.5e9, 0.30, 2.8e6, 0.7e6, 0.8e6}, PlaneState::stress)
                           .normal_stiffness;
  EXPECT_GT(rel(printed, 7.31e5 * MPa_per_mm), 0.08);
  // Table 6-10: delta_ut of the "Brazilian" t_c sweep (3 digits: tolerance 1 %).
  // They follow from Eq 5-11 with the plane-strain G_f (79.3 J/m^2), not the
  // plane-stress 87.1 J/m^2 the text quotes beside them (that gives 10 % more).
  const double t_c[]     = {2.8e6, 5.6e6, 11.2e6, 19.6e6};
  const double delta_u[] = {0.0566e-3, 0.0283e-3, 0.0142e-3, 0.0081e-3};
  for (int i = 0; i < 4; ++i)
    EXPECT_LT(rel(ultimate_opening_from_fracture_energy(comp.fracture_energy, t_c[i], bts.normal_stiffness),
                  delta_u[i]),
              1e-2)
      << "t_c = " << t_c[i];
}
