// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// Every branch of the rate-independent CFM law (spec §3), one behaviour per test.
#include <cfm/laws/cfm_law.h>
#include <cfm/laws/interface_kinematics.h>

#include "../support/granite_law.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace cfm::laws;

namespace
{
  const double e = std::exp(1.0);

  CfmLawParameters granite() { return cfm::test::granite_law(); }

  // A law whose numbers are easy to read: k 1, t_c 1, delta_ct = e, delta_ut = 10;
  // open shear on k_s (weighted delta_eff) unless the test says otherwise.
  CfmLawParameters unit_law(const bool orthotropic = true)
  {
    CfmLawParameters p{};
    p.orthotropic_tension = orthotropic;
    p.normal_stiffness = 1;
    p.shear_stiffness  = 0.5;
    p.tensile_strength = 1;
    p.cohesion         = 2;
    p.friction_angle   = std::atan(0.6);
    p.ultimate_opening = 10;
    p.finalize();
    return p;
  }

  double relative(double a, double b) { return std::abs(a - b) / std::max(std::abs(b), 1e-300); }
} // namespace

TEST(CfmLaw, HardeningFollowsExponentialAndIsReversible)
{
  const auto       p = unit_law();
  InterfaceHistory h;
  for (const double d : {0.1, 1.0, 2.0, 2.5, 1.0, 0.3})
    {
      const auto t = evaluate(p, d, 0.0, h);
      // Eq 5-3 first branch; exact up to rounding.
      EXPECT_NEAR(t.normal, d * std::exp(-d / e), 1e-15) << "delta_n = " << d;
      EXPECT_EQ(t.shear, 0.0);
    }
  EXPECT_EQ(damage(p, h), 0.0);
}

TEST(CfmLaw, PeakOfHardeningIsTensileStrengthAndTractionIsContinuousThere)
{
  const auto       p = granite();
  InterfaceHistory h1, h2;
  const double     below = evaluate(p, p.critical_opening * (1 - 1e-9), 0, h1).normal;
  const double     above = evaluate(p, p.critical_opening * (1 + 1e-9), 0, h2).normal;
  // sigma(delta_ct) = k_t delta_ct / e = t_c (Eq 5-4); both sides within 1e-8.
  EXPECT_LT(relative(below, p.tensile_strength), 1e-8);
  EXPECT_LT(relative(above, p.tensile_strength), 1e-8);
}

TEST(CfmLaw, SofteningIsLinearInDamage)
{
  const auto       p = unit_law();
  InterfaceHistory h;
  evaluate(p, 2.0, 0, h);
  for (const double d : {3.0, 5.0, 8.0, 9.9})
    {
      const double D = (d - e) / (10 - e); // Eq 5-5
      EXPECT_NEAR(evaluate(p, d, 0, h).normal, 1.0 * (1 - D), 1e-14);
      EXPECT_NEAR(damage(p, h), D, 1e-14);
    }
}

TEST(CfmLaw, UnloadAndReloadAlongTheSecant)
{
  const auto       p = unit_law();
  InterfaceHistory h;
  evaluate(p, 6.0, 0, h);
  const double D     = (6.0 - e) / (10 - e);
  const double k_red = (1 - D) / 6.0; // Fig 5-1a
  EXPECT_NEAR(evaluate(p, 3.0, 0, h).normal, k_red * 3.0, 1e-15);
  EXPECT_NEAR(evaluate(p, 0.5, 0, h).normal, k_red * 0.5, 1e-15);
  EXPECT_NEAR(evaluate(p, 6.0, 0, h).normal, 1 - D, 1e-15); // back on the envelope
  EXPECT_NEAR(damage(p, h), D, 1e-15);                       // reloading did not damage
  EXPECT_NEAR(evaluate(p, 7.0, 0, h).normal, 1 - (7.0 - e) / (10 - e), 1e-15);
}

TEST(CfmLaw, FailureLeavesOnlyPenaltyAndFriction)
{
  const auto       p = unit_law();
  InterfaceHistory h;
  evaluate(p, 10.5, 0, h);
  EXPECT_TRUE(h.broken);
  EXPECT_EQ(damage(p, h), 1.0);
  EXPECT_EQ(evaluate(p, 1.0, 0.2, h).normal, 0.0); // no tension after failure
  EXPECT_EQ(evaluate(p, 0.5, 0.0, h).normal, 0.0);
  const auto t = evaluate(p, -0.2, 0.0, h);
  EXPECT_DOUBLE_EQ(t.normal, -0.2); // compressive penalty k_t delta_n
}

TEST(CfmLaw, CompressionPenaltyIsLinearAndElastic)
{
  const auto       p = granite();
  InterfaceHistory h;
  for (const double d : {-1e-9, -1e-6, -1e-4, -1e-6})
    EXPECT_DOUBLE_EQ(evaluate(p, d, 0, h).normal, p.normal_stiffness * d);
  EXPECT_EQ(damage(p, h), 0.0);
  EXPECT_FALSE(h.broken);
}

TEST(CfmLaw, CompressionShearHardeningPeaksAtCohesion)
{
  const auto       p = unit_law();
  InterfaceHistory h;
  const double     dcs = e * 2 / 0.5; // Eq 5-7
  EXPECT_NEAR(p.critical_slip, dcs, 1e-15);
  for (const double s : {0.5, 2.0, -3.0, 5.0})
    {
      const auto t = evaluate(p, -1.0, s, h);
      EXPECT_NEAR(t.shear, 0.5 * s * std::exp(-std::abs(s) / dcs), 1e-15); // Eq 5-6
    }
  InterfaceHistory h1, h2;
  const double     below = evaluate(p, -1.0, dcs * (1 - 1e-9), h1).shear;
  EXPECT_NEAR(below, 2.0, 1e-8); // c_c at delta_cs
  EXPECT_FALSE(h1.broken);
  // Traction continuity at delta_cs: just past it the bond breaks, and friction
  // carries the last traction on as long as the Coulomb limit is not lower.
  evaluate(p, -10.0, dcs * (1 - 1e-9), h2);
  const double above = evaluate(p, -10.0, dcs * (1 + 1e-9), h2).shear;
  EXPECT_TRUE(h2.broken);
  // Elastic friction predictor: c_c + k_s * (2e-9 delta_cs) = c_c + 1.1e-8.
  EXPECT_NEAR(above, 2.0, 2e-8);
}

TEST(CfmLaw, ResidualFrictionSticksAndSlips)
{
  const auto       p = unit_law();
  InterfaceHistory h;
  const double     dn = -1.0, limit = 1.0 * 0.6; // sigma_res = -k_t delta_n tan(phi_c)
  double           s  = 0;
  for (; s < 12; s += 0.01) // past delta_cs = 10.87
    evaluate(p, dn, s, h);
  EXPECT_TRUE(h.broken);
  EXPECT_NEAR(evaluate(p, dn, s, h).shear, limit, 1e-14); // slipping at the limit
  const double dissipated = h.shear_dissipated;
  EXPECT_NEAR(evaluate(p, dn, s + 0.1, h).shear, limit, 1e-14);
  EXPECT_GT(h.shear_dissipated, dissipated);
  // Reversal: elastic stick with k_s, Eq 5-8.
  EXPECT_NEAR(evaluate(p, dn, s + 0.1 - 0.4, h).shear, limit - 0.5 * 0.4, 1e-12);
  const double stuck = h.shear_dissipated;
  EXPECT_NEAR(evaluate(p, dn, s + 0.1 - 0.8, h).shear, limit - 0.5 * 0.8, 1e-12);
  EXPECT_DOUBLE_EQ(h.shear_dissipated, stuck); // no dissipation while sticking
  EXPECT_NEAR(evaluate(p, dn, s + 0.1 - 5.0, h).shear, -limit, 1e-12); // slips the other way
  // A higher normal pressure raises the limit in proportion.
  EXPECT_NEAR(evaluate(p, 2 * dn, s - 10, h).shear, -2 * limit, 1e-12);
}

TEST(CfmLaw, MixedModeUsesEffectiveOpening)
{
  const auto       p = unit_law(); // k_s/k_t = 0.5
  InterfaceHistory h;
  const double     dn = 3.0, ds = 4.0, deff = std::sqrt(9.0 + 0.5 * 16.0); // weighted Eq 5-2
  const auto       t = evaluate(p, dn, ds, h);
  const double     sigma = 1 - (deff - e) / (10 - e);
  EXPECT_NEAR(t.normal, sigma * dn / deff, 1e-15);      // Eq 5-9
  EXPECT_NEAR(t.shear, 0.5 * sigma * ds / deff, 1e-15); // Eq 5-10, weighted
  EXPECT_NEAR(h.max_opening, deff, 1e-15);
  // The letter of the thesis (shear on k_t when open): delta_eff = 5.
  auto q = unit_law(false);
  InterfaceHistory h1;
  const auto       t1 = evaluate(q, dn, ds, h1);
  const double     s1 = 1 - (5.0 - e) / (10 - e);
  EXPECT_NEAR(t1.normal, s1 * dn / 5.0, 1e-15);
  EXPECT_NEAR(t1.shear, s1 * ds / 5.0, 1e-15);
  // Pure sliding with delta_n = 0 counts as opening: it fails at
  // sqrt(k_s/k_t) |delta_s| = delta_ut.
  InterfaceHistory h2;
  evaluate(p, 0.0, -0.99 * 10 / std::sqrt(0.5), h2);
  EXPECT_FALSE(h2.broken);
  evaluate(p, 0.0, -1.01 * 10 / std::sqrt(0.5), h2);
  EXPECT_TRUE(h2.broken);
}

TEST(CfmLaw, InitialShearStiffnessIsKsOpenAndClosed)
{
  // Orthotropic: k_t normal, k_s shear, on both sides of delta_n = 0 (thesis §5.1).
  auto p                = granite();
  p.orthotropic_tension = true;
  p.finalize();
  const double ds = 1e-6 * p.critical_slip;
  for (const double dn : {1e-3 * p.critical_opening, -1e-3 * p.critical_opening})
    {
      InterfaceHistory h;
      const auto       t = evaluate(p, dn, ds, h);
      EXPECT_LT(relative(t.shear, p.shear_stiffness * ds), 2e-3) << "delta_n = " << dn;
      EXPECT_LT(relative(t.normal, p.normal_stiffness * dn), 2e-3);
    }
}

TEST(CfmLaw, DamageNeverDecreasesOnRandomPaths)
{
  std::mt19937                           rng(42);
  std::uniform_real_distribution<double> step(-0.6, 0.6);
  for (int path = 0; path < 400; ++path)
    {
      const auto       p = unit_law(path % 2 == 0); // both open-shear options
      InterfaceHistory h;
      double           dn = 0, ds = 0, previous = 0;
      for (int i = 0; i < 400; ++i)
        {
          dn += step(rng);
          ds += step(rng);
          evaluate(p, dn, ds, h);
          const double D = damage(p, h);
          ASSERT_GE(D, previous) << "path " << path << " step " << i;
          ASSERT_GE(h.shear_dissipated, 0.0);
          previous = D;
        }
    }
}

TEST(CfmLaw, FrameRotationChangesNothingButTheFrame)
{
  const auto                             p = granite();
  std::mt19937                           rng(7);
  std::uniform_real_distribution<double> unit(-1, 1), angle(0, 2 * M_PI);
  for (int trial = 0; trial < 1000; ++trial)
    {
      const double a = angle(rng), r = angle(rng);
      const double nx = std::cos(a), ny = std::sin(a);
      const double jx = 2e-7 * unit(rng), jy = 2e-7 * unit(rng);
      const double c = std::cos(r), s = std::sin(r);
      InterfaceHistory h1, h2;
      double           f1x, f1y, f2x, f2y, dn1, ds1, dn2, ds2;
      interface_force(p, nx, ny, jx, jy, 1.0, h1, f1x, f1y, dn1, ds1);
      interface_force(p, c * nx - s * ny, s * nx + c * ny, c * jx - s * jy, s * jx + c * jy, 1.0,
                      h2, f2x, f2y, dn2, ds2);
      const double scale = std::hypot(f1x, f1y) + 1e-300;
      // Rotating normal and jump together rotates the force: to rounding.
      EXPECT_LT(std::abs(c * f1x - s * f1y - f2x) / scale, 1e-12);
      EXPECT_LT(std::abs(s * f1x + c * f1y - f2y) / scale, 1e-12);
      EXPECT_NEAR(dn1, dn2, 1e-20);
      EXPECT_NEAR(ds1, ds2, 1e-20);
    }
}

TEST(CfmLaw, FullOpeningDissipatesTheFractureEnergy)
{
  const auto p = granite();
  // Closed form (Eq 5-11, with the erratum delta_ca = delta_ct).
  EXPECT_LT(relative(fracture_energy(p), 436.0), 1e-12);
  InterfaceHistory h;
  // Drive a pure opening in N equal increments; book work by the trapezoid rule.
  const int    N     = 2000000;
  const double end   = 1.2 * p.ultimate_opening;
  double       work  = 0, t_old = 0;
  for (int i = 1; i <= N; ++i)
    {
      const double d = end * i / N;
      const double t = evaluate(p, d, 0, h).normal;
      work += 0.5 * (t + t_old) * end / N;
      t_old = t;
      if (i == N / 3) // mid-softening: work = stored + dissipated
        {
          EXPECT_LT(relative(work, stored_energy(p, d, 0, h) + tensile_dissipated_energy(p, h)), 1e-8);
        }
    }
  // Trapezoid error ~ 2 h^2/(delta_ct delta_ut) ~ 8e-10 (the hardening branch spans
  // only ~1500 increments); 1e-8 is the bound.
  EXPECT_LT(relative(work, 436.0), 1e-8);
  EXPECT_LT(relative(tensile_dissipated_energy(p, h), 436.0), 1e-12);
  EXPECT_EQ(stored_energy(p, end, 0, h), 0.0);
}

TEST(CfmLaw, ShearPathBooksWorkAsStoredPlusDissipated)
{
  const auto       p = unit_law();
  InterfaceHistory h;
  const double     dn = -3.0;
  double           s = 0, work = 0, t_old = 0;
  auto             go = [&](double target) {
    const int n = 20000;
    const double s0 = s;
    for (int i = 1; i <= n; ++i)
      {
        const double si = s0 + (target - s0) * i / n;
        const double t  = evaluate(p, dn, si, h).shear;
        work += 0.5 * (t + t_old) * (si - s);
        t_old = t, s = si;
      }
  };
  evaluate(p, dn, 0, h);
  go(15); // past delta_cs: bond breaks, friction slips
  go(5);  // reversal, stick then slip
  go(9);
  const double stored_shear = stored_energy(p, dn, s, h) - 0.5 * 9.0; // minus the normal part
  // The trapezoid work misses O(k_s h^2) at each stick/slip transition and at the
  // bond failure (h = 7.5e-4 here): ~3e-6 relative; 1e-5 leaves room, while a
  // wrong branch energy would be off by percents.
  EXPECT_LT(relative(work, stored_shear + h.shear_dissipated), 1e-5);
}

TEST(CfmLaw, InconsistentParametersAreRefused)
{
  auto p             = unit_law();
  p.ultimate_opening = 1.0; // below delta_ct = e
  EXPECT_THROW(p.finalize(), std::invalid_argument);
  auto q             = unit_law();
  q.normal_stiffness = -1;
  EXPECT_THROW(q.finalize(), std::invalid_argument);
}

TEST(CfmLaw, DamagedBondClosesWithoutTractionOrEnergyJump)
{
  // Secant closure (doc/model-notes.md): at delta_n = 0 the shear traction and
  // the stored energy of a damaged point are the same from both sides.
  const auto p = unit_law();
  for (const bool secant : {true, false})
    {
      auto q           = p;
      q.secant_closure = secant;
      InterfaceHistory open, closed;
      evaluate(q, 5.0, 0, open); // damage it: D = (5 - e)/(10 - e)
      closed               = open;
      const double s       = 1.5;
      const auto   t_open  = evaluate(q, 1e-12, s, open);
      const auto   t_close = evaluate(q, -1e-12, s, closed);
      const double jump    = std::abs(t_open.shear - t_close.shear);
      const double energy_jump =
        std::abs(stored_energy(q, 1e-12, s, open) - stored_energy(q, -1e-12, s, closed));
      if (secant)
        {
          EXPECT_LT(jump, 1e-11);
          EXPECT_LT(energy_jump, 1e-11);
        }
      else // the spec's c_c(1-D) variant jumps: documents why it is not the default
        EXPECT_GT(jump, 0.1);
    }
}

TEST(CfmLaw, FrictionBooksTheTrapezoidalWorkWhenThePressureChanges)
{
  // A broken point slides back and forth while its pressure rises and falls, then
  // its faces separate. Central differences do the trapezoidal work of the traction
  // (issue 8); the books -- the friction spring's stored energy plus the booked
  // dissipation -- must equal it to round-off on every step, also with coarse
  // steps. (The old booking, limit x plastic slip, missed (T - T_old)/2 x plastic
  // slip per sliding step: 1.4 % of the external work in a fragmenting plate.)
  const auto       p = unit_law();
  InterfaceHistory h;
  h.broken      = 1;
  h.max_opening = p.ultimate_opening;
  double dn = -1, ds = 0, t_old = 0, shear_work = 0;
  evaluate(p, dn, ds, h);
  double worst = 0;
  for (int i = 1; i <= 400; ++i)
    {
      const double dn_new = -1.0 - 0.8 * std::sin(0.05 * i); // pressure 0.2 ... 1.8
      const double ds_new = 3.0 * std::sin(0.031 * i);       // slides both ways
      const double t      = evaluate(p, dn_new, ds_new, h).shear;
      shear_work += 0.5 * (t + t_old) * (ds_new - ds);
      t_old = t, dn = dn_new, ds = ds_new;
      const double books = 0.5 * h.shear_traction * h.shear_traction / p.shear_stiffness +
                           h.shear_dissipated;
      worst = std::max(worst, std::abs(books - shear_work) / std::max(shear_work, 1e-300));
    }
  EXPECT_GT(h.shear_dissipated, 1.0); // it did slide a lot
  EXPECT_LT(worst, 1e-12);
  // The faces separate: the spring lets go and what it held is dissipated.
  const double t = evaluate(p, 0.5, ds + 0.01, h).shear;
  shear_work += 0.5 * (t + t_old) * 0.01;
  EXPECT_EQ(t, 0.0);
  EXPECT_NEAR(h.shear_dissipated, shear_work, 1e-12 * shear_work);
}
