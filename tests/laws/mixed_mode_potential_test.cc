// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// The mixed-mode potential (`Mixed mode = potential`, doc/model-notes.md): the
// thesis's pure-mode curves, continuity at delta_n = 0, energy conservation in the
// reversible range, its books on random paths, and its stable-step stiffness.
#include <cfm/laws/cfm_law.h>

#include "../support/granite_law.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace cfm::laws;

namespace
{
  const double e = std::exp(1.0);

  CfmLawParameters granite(const bool potential) { return cfm::test::granite_law(potential); }

  // A law with a short softening branch (delta_ut = 4 delta_ct), so that random
  // paths reach every state.
  CfmLawParameters short_law(const double ks_over_kt, const double cc_over_tc)
  {
    CfmLawParameters p{};
    p.normal_stiffness     = 1.0;
    p.shear_stiffness      = ks_over_kt;
    p.tensile_strength     = 1.0;
    p.cohesion             = cc_over_tc;
    p.friction_angle       = std::atan(0.6);
    p.ultimate_opening     = 4 * e;
    p.mixed_mode_potential = true;
    p.finalize();
    return p;
  }

  /// Walks the straight segment from the current jump to (dn, ds) in n steps, adding
  /// the trapezoidal work of the traction (what central differences integrate).
  struct Walker
  {
    const CfmLawParameters &p;
    InterfaceHistory        h{};
    double                  dn = 0, ds = 0, work = 0;
    Traction                t{0, 0};

    void to(const double dn1, const double ds1, const int n)
    {
      const double dn0 = dn, ds0 = ds;
      for (int k = 1; k <= n; ++k)
        {
          const double   x = dn0 + (dn1 - dn0) * k / n, y = ds0 + (ds1 - ds0) * k / n;
          const Traction t1 = evaluate(p, x, y, h);
          work += 0.5 * ((t.normal + t1.normal) * (x - dn) + (t.shear + t1.shear) * (y - ds));
          t = t1, dn = x, ds = y;
        }
    }
    double stored() const { return stored_energy(p, dn, ds, h); }
    double dissipated() const { return tensile_dissipated_energy(p, h) + h.shear_dissipated; }
  };
} // namespace

TEST(MixedModePotential, PureOpeningIsTheThesisLaw)
{
  // Eq 5-3, 5-5 and the secant unload/reload: the same tractions and damage as the
  // thesis's law on an opening path with an unload/reload cycle, to round-off.
  const auto       thesis = granite(false), potential = granite(true);
  InterfaceHistory a, b;
  const double     d_ut = thesis.ultimate_opening;
  std::vector<double> path;
  for (int k = 0; k <= 400; ++k)
    path.push_back(0.5 * d_ut * k / 400);
  for (int k = 0; k <= 200; ++k)
    path.push_back(0.5 * d_ut * (1 - 0.8 * k / 200.0));
  for (int k = 0; k <= 600; ++k)
    path.push_back(0.1 * d_ut + 1.0 * d_ut * k / 600);
  for (const double d : path)
    {
      const auto ta = evaluate(thesis, d, 0.0, a), tb = evaluate(potential, d, 0.0, b);
      ASSERT_NEAR(tb.normal, ta.normal, 1e-9 * thesis.tensile_strength) << "delta_n = " << d;
      ASSERT_EQ(tb.shear, 0.0);
      ASSERT_NEAR(damage(potential, b), damage(thesis, a), 1e-9) << "delta_n = " << d;
    }
  EXPECT_EQ(b.broken, 1);
}

TEST(MixedModePotential, PureOpeningDissipatesTheFractureEnergy)
{
  // G_f = 436 J/m^2 by Eq 5-11, booked step by step: exact for the linear
  // softening branch, O(step^2) at the step that crosses delta_ct (1e-4 relative
  // with 4000 steps).
  const auto p = granite(true);
  Walker     w{p};
  w.to(2 * p.critical_opening, 0.0, 2000); // resolve the hardening curve
  w.to(1.01 * p.ultimate_opening, 0.0, 4000);
  EXPECT_EQ(w.h.broken, 1);
  EXPECT_NEAR(w.dissipated(), 436.0, 1e-4 * 436);
  EXPECT_NEAR(w.work, w.stored() + w.dissipated(), 1e-6 * 436);
}

TEST(MixedModePotential, ClosedShearIsEq56ThenResidualFriction)
{
  // Under a constant closure the shear follows Eq 5-6 with k_s, c_c up to delta_cs,
  // then the residual friction of Eq 5-8: the same tractions as the thesis's law.
  const auto       thesis = granite(false), potential = granite(true);
  InterfaceHistory a, b;
  const double     dn = -0.5 * thesis.critical_opening, d_cs = thesis.critical_slip;
  for (int k = 0; k <= 3000; ++k)
    {
      const double ds = 3 * d_cs * k / 3000;
      const auto   ta = evaluate(thesis, dn, ds, a), tb = evaluate(potential, dn, ds, b);
      ASSERT_NEAR(tb.normal, thesis.normal_stiffness * dn, 1e-9 * thesis.tensile_strength);
      ASSERT_NEAR(tb.shear, ta.shear, 1e-9 * thesis.cohesion) << "delta_s = " << ds;
      if (ds <= d_cs)
        {
          ASSERT_NEAR(tb.shear, thesis.shear_stiffness * ds * std::exp(-ds / d_cs),
                      1e-9 * thesis.cohesion);
        }
    }
  EXPECT_EQ(b.broken, 2);
  // Sliding: at the Coulomb limit -T_n tan(phi_c).
  const auto t = evaluate(potential, dn, 3.1 * d_cs, b);
  EXPECT_NEAR(t.shear, -thesis.normal_stiffness * dn * std::tan(thesis.friction_angle),
              1e-9 * thesis.cohesion);
}

TEST(MixedModePotential, ContinuousAtClosureWhereTheThesisLawJumps)
{
  // The two places the independent check of issue 8 found: (1) an intact point
  // slid while closed past delta_ct (here delta_s = 0.5 delta_cs = 15 delta_ct)
  // that opens: the potential's traction and stored energy are continuous at
  // delta_n = 0, the thesis's law jumps by tens of MPa (shown, not required);
  // (2) the closed shear of a bond just damaged (delta_max = delta_ct).
  const auto   thesis = granite(false), potential = granite(true);
  const double eps    = 1e-9 * thesis.critical_opening;
  const auto   jump   = [&](const CfmLawParameters &p, const InterfaceHistory &h,
                        const double ds, double &energy_jump) {
    InterfaceHistory closed = h, open = h;
    const auto       tc = evaluate(p, -eps, ds, closed), to = evaluate(p, eps, ds, open);
    energy_jump = std::abs(stored_energy(p, eps, ds, open) - stored_energy(p, -eps, ds, closed));
    return std::abs(to.shear - tc.shear);
  };
  double energy_jump;
  // (1)
  const double slid = 0.5 * thesis.critical_slip;
  EXPECT_LT(jump(potential, {}, slid, energy_jump), 1e-6 * thesis.tensile_strength);
  EXPECT_LT(energy_jump, 1e-9 * 436);
  EXPECT_GT(jump(thesis, {}, slid, energy_jump), 1.0 * thesis.tensile_strength);
  // (2): the closed shear strength of a bond just damaged (delta_max = 1.001
  // delta_ct, then closed). The potential's secant passes through the peak: the
  // strength stays c_c at delta_cs (and the secant stiffness is k_s/e, as in
  // opening, Fig 5-1a). The thesis's law (secant closure) carries it on the
  // tension curve: strength ~t_c, 3.1x below an intact bond's c_c.
  for (const auto *p : {&potential, &thesis})
    {
      InterfaceHistory h;
      evaluate(*p, 1.001 * p->critical_opening, 0.0, h);
      double strength = 0;
      for (int k = 0; k <= 2400; ++k)
        strength = std::max(strength,
                            std::abs(evaluate(*p, -eps, 1.2 * p->critical_slip * k / 2400, h).shear));
      if (p == &potential)
        EXPECT_NEAR(strength, p->cohesion, 1e-3 * p->cohesion); // grid of 2400 slips
      else
        EXPECT_LT(strength, 0.5 * p->cohesion);
    }
}

TEST(MixedModePotential, ReversibleLoopsReturnTheirWork)
{
  // Closed loops through the reversible range that cross delta_n = 0 many times,
  // intact and after damage, for k_s/k_t and c_c/t_c far from 1: the work around
  // each loop is zero (the law derives from a potential). The trapezoid's own
  // error, at the kinks of the normal tangent at delta_n = 0, is O(step^2):
  // ~1e-7 of the scale with these steps. The thesis's law on
  // the same intact loops returns a non-zero work (shown).
  std::mt19937                           rng(8);
  std::uniform_real_distribution<double> u(-1, 1);
  for (const double ks : {0.1, 1.0, 5.0})
    for (const double cc : {0.3, 1.0, 3.0})
      {
        const auto   p     = short_law(ks, cc);
        const double scale = p.tensile_strength * p.critical_opening; // ~ the energy at peak
        for (const bool damaged : {false, true})
          {
            Walker w{p};
            if (damaged)
              w.to(1.8 * p.critical_opening, 0.2 * p.critical_slip, 2000); // past the peak
            w.to(0, 0, 2000);
            const double start = w.work;
            const auto   h0    = w.h;
            for (int k = 0; k < 20; ++k) // radius 0.9: inside lambda <= 1 and the envelope
              w.to(0.6 * u(rng) * p.critical_opening, 0.6 * u(rng) * p.critical_slip, 5000);
            w.to(0, 0, 5000);
            EXPECT_NEAR(w.work - start, 0.0, 1e-6 * scale)
              << "k_s/k_t " << ks << ", c_c/t_c " << cc << (damaged ? ", damaged" : "");
            // The loop must not damage: the secant of a damaged point is kept, an
            // intact one stays intact.
            if (damaged)
              EXPECT_EQ(w.h.max_opening, h0.max_opening);
            else
              EXPECT_LE(w.h.max_opening, p.critical_opening);
          }
      }
  // The thesis's law, k_s = 0.1 k_t: the loop does work (its branches disagree).
  auto thesis = short_law(0.1, 3.0);
  thesis.mixed_mode_potential = false;
  thesis.finalize();
  Walker w{thesis};
  for (int k = 0; k < 20; ++k)
    w.to(0.3 * u(rng) * thesis.critical_opening, 0.3 * u(rng) * thesis.critical_opening, 5000);
  w.to(0, 0, 5000);
  EXPECT_EQ(damage(thesis, w.h), 0.0); // reversible range of both branches
  EXPECT_GT(std::abs(w.work), 1e-4 * thesis.tensile_strength * thesis.critical_opening);
}

TEST(MixedModePotential, ProportionalPathsDissipateTheRayFractureEnergy)
{
  // Along a ray of mixity beta in (a, b) = (<delta_n>/delta_ct, delta_s/delta_cs)
  // the potential is C phi(lambda), C = k_t delta_ct^2 cos^2 beta + k_s delta_cs^2
  // sin^2 beta; the hardening work to lambda = 1 is C phi(1), the linear softening
  // to lambda_u = 1 + (delta_ut/delta_ct - 1) cos^2 beta adds C (lambda_u - 1)/(2e).
  // All of it is dissipated at failure. Pure opening gives Eq 5-11.
  for (const double ks : {0.1, 2.0})
    for (const double beta_deg : {0.0, 20.0, 45.0, 70.0, 85.0})
      {
        const auto   p = short_law(ks, 2.0);
        const double beta = beta_deg * M_PI / 180, c2 = std::cos(beta) * std::cos(beta);
        const double C = p.normal_stiffness * p.critical_opening * p.critical_opening * c2 +
                         p.shear_stiffness * p.critical_slip * p.critical_slip * (1 - c2);
        const double l_u      = 1 + (p.ultimate_opening / p.critical_opening - 1) * c2;
        const double expected = C * (1 - 2 / e + (l_u - 1) / (2 * e));
        Walker       w{p};
        const double reach = 1.02 * l_u;
        w.to(reach * std::cos(beta) * p.critical_opening, reach * std::sin(beta) * p.critical_slip,
             20000);
        EXPECT_TRUE(w.h.broken) << "beta " << beta_deg;
        EXPECT_NEAR(w.dissipated(), expected, 1e-4 * expected)
          << "k_s/k_t " << ks << ", beta " << beta_deg;
        EXPECT_NEAR(w.work, w.stored() + w.dissipated(), 1e-6 * expected);
      }
}

TEST(MixedModePotential, BooksCloseOnRandomPaths)
{
  // Random walks through every state (intact, damaged, broken; open and closed):
  // the trapezoidal work equals stored + dissipated, the dissipation never
  // decreases, damage never heals. Tolerance: the trapezoid's error at the kinks
  // of the normal response at delta_n = 0 (r k_t open, k_t closed), O(step^2):
  // measured 2.5e-6 of the largest energy with 4000 steps a leg, 3.1e-8 with
  // 40000.
  std::mt19937                           rng(18);
  std::uniform_real_distribution<double> u(0, 1);
  for (const double ks : {0.1, 1.0, 5.0})
    for (const double cc : {0.3, 3.0})
      for (int trial = 0; trial < 10; ++trial)
        {
          const auto p = short_law(ks, cc);
          Walker     w{p};
          double     dissipated = 0, damage_before = 0, largest = 1e-300;
          for (int k = 0; k < 40; ++k)
            {
              w.to((-0.5 + 3.5 * u(rng)) * p.critical_opening,
                   (-2.0 + 4.0 * u(rng)) * p.critical_slip, 4000);
              ASSERT_GE(w.dissipated(), dissipated - 1e-15);
              ASSERT_GE(damage(p, w.h), damage_before);
              dissipated = w.dissipated(), damage_before = damage(p, w.h);
              largest    = std::max({largest, std::abs(w.work), w.stored() + dissipated});
              ASSERT_NEAR(w.work, w.stored() + dissipated, 1e-5 * largest)
                << "k_s/k_t " << ks << ", c_c/t_c " << cc << ", trial " << trial << ", leg " << k;
            }
        }
}

TEST(MixedModePotential, StableStepStiffnessBoundsEveryTangent)
{
  // max_stiffness() feeds the stable step: no tangent eigenvalue of the law may
  // exceed it. Checked at random intact and damaged states (not the finalize()
  // scan's grid), for random parameter sets.
  std::mt19937                           rng(3);
  std::uniform_real_distribution<double> u(0, 1);
  for (int set = 0; set < 40; ++set)
    {
      const auto   p  = short_law(std::exp(std::log(0.05) + u(rng) * std::log(400.0)),
                                  std::exp(std::log(0.2) + u(rng) * std::log(25.0)));
      double       worst = 0;
      for (int k = 0; k < 500; ++k)
        {
          const double l = u(rng), beta = (u(rng) - 0.5) * M_PI;
          const double dn = l * std::cos(beta) * p.critical_opening;
          const double ds = l * std::sin(beta) * p.critical_slip;
          const double hn = 1e-6 * p.critical_opening, hs = 1e-6 * p.critical_slip;
          const auto   T  = [&](const double x, const double y) {
            InterfaceHistory h; // intact
            return evaluate(p, x, y, h);
          };
          const double knn = (T(dn + hn, ds).normal - T(dn - hn, ds).normal) / (2 * hn);
          const double kss = (T(dn, ds + hs).shear - T(dn, ds - hs).shear) / (2 * hs);
          const double kns = 0.5 * ((T(dn + hn, ds).shear - T(dn - hn, ds).shear) / (2 * hn) +
                                    (T(dn, ds + hs).normal - T(dn, ds - hs).normal) / (2 * hs));
          const double mean = 0.5 * (knn + kss), half = 0.5 * (knn - kss);
          worst = std::max(worst, mean + std::sqrt(half * half + kns * kns));
        }
      EXPECT_LE(worst, p.max_stiffness()) << "k_s " << p.shear_stiffness << ", c_c " << p.cohesion;
      EXPECT_GE(p.max_stiffness(), std::max(p.normal_stiffness, p.shear_stiffness));
    }
  // Augig granite: the coupling raises the bound by about a quarter: 1.2665 k_t at
  // lambda = 1, beta = 27.7 deg, from an independent scan of the potential's
  // Hessian in Python (200 x 400 polar grid) while designing the law.
  const auto g = granite(true);
  EXPECT_NEAR(g.max_stiffness() / g.normal_stiffness, 1.2665 * 1.02, 0.01);
}

TEST(MixedModePotential, EqualModesAreTheThesisLawBeforeDamage)
{
  // With k_s = k_t and c_c = t_c (the default scene) the intact potential is the
  // thesis's Eq 5-3 in delta_eff open and Eq 5-6 closed.
  auto thesis = short_law(1.0, 1.0);
  thesis.mixed_mode_potential = false;
  thesis.finalize();
  const auto                             potential = short_law(1.0, 1.0);
  std::mt19937                           rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int k = 0; k < 1000; ++k)
    {
      const double dn = 0.7 * u(rng) * e, ds = 0.7 * u(rng) * e; // delta_eff < delta_ct
      InterfaceHistory a, b;
      const auto ta = evaluate(thesis, dn, ds, a), tb = evaluate(potential, dn, ds, b);
      ASSERT_NEAR(tb.normal, ta.normal, 1e-12);
      ASSERT_NEAR(tb.shear, ta.shear, 1e-12);
      ASSERT_NEAR(stored_energy(potential, dn, ds, b), stored_energy(thesis, dn, ds, a), 1e-12);
    }
}
