// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// `Law = bilinear` (source/laws/bilinear.cc) against its closed forms: the pure
// curves, the quadratic stress criterion at the onset, the energy of a failure
// along any mode mixity, secant unloading, friction once failed, and the inputs
// it refuses. (The generic checks every law passes are in law_registry_test.cc.)
#include <cfm/laws/law.h>

#include <gtest/gtest.h>

#include <cmath>

using namespace cfm::laws;

namespace
{
  // Numbers easy to follow by hand: k_t = 1e15 Pa/m, t_c = 10 MPa (delta_0n =
  // 10 nm), k_s = 0.5e15, c_c = 20 MPa (delta_0s = 40 nm), G_I = 100 J/m^2
  // (delta_f = 2 G/t_c = 20 um, lambda_fI = 2 G k_t/t_c^2 = 2000).
  CohesiveProperties simple()
  {
    CohesiveProperties c;
    c.normal_stiffness = 1e15;
    c.shear_stiffness  = 0.5e15;
    c.tensile_strength = 10e6;
    c.cohesion         = 20e6;
    c.friction_angle   = std::atan(0.6);
    c.fracture_energy  = 100;
    return c;
  }

  /// Drives a point from its state along a straight path to (dn, ds) in n steps.
  Traction walk(const Law &law, PointHistory &h, double &n0, double &s0, const double dn,
                const double ds, const int n = 20000)
  {
    Traction t{0, 0};
    for (int i = 1; i <= n; ++i)
      t = law.evaluate(n0 + (dn - n0) * i / n, s0 + (ds - s0) * i / n, 0.0, h);
    n0 = dn, s0 = ds;
    return t;
  }
} // namespace

TEST(Bilinear, PureOpeningRisesToTheStrengthAndSoftensLinearlyToTheFinalOpening)
{
  const auto   law = make_law("bilinear", simple());
  PointHistory h   = law->initial(false);
  // Elastic to the peak: T = k_t delta up to t_c at delta_0 = 10 nm.
  EXPECT_DOUBLE_EQ(law->evaluate(5e-9, 0, 0, h).normal, 5e6);
  EXPECT_DOUBLE_EQ(law->evaluate(10e-9, 0, 0, h).normal, 10e6);
  EXPECT_EQ(law->damage(h), 0.0);
  // Linear to zero at delta_f = 20 um: half way down at (delta_0 + delta_f)/2.
  const double mid = 0.5 * (10e-9 + 20e-6);
  EXPECT_NEAR(law->evaluate(mid, 0, 0, h).normal, 5e6, 1e-6 * 5e6);
  EXPECT_NEAR(law->properties().ultimate_opening, 20e-6, 1e-18);
  EXPECT_DOUBLE_EQ(law->fracture_energy(), 100);
  // The secant there: (1 - D) k_t mid = 5 MPa.
  EXPECT_NEAR(law->damage(h), 1 - 5e6 / (1e15 * mid), 1e-12);
  law->evaluate(20.0001e-6, 0, 0, h);
  EXPECT_EQ(h.broken, failed_in_tension);
  EXPECT_EQ(law->evaluate(30e-6, 0, 0, h).normal, 0.0);
}

TEST(Bilinear, DamageStartsOnTheQuadraticStressCriterion)
{
  // On rays of every mixity the last undamaged jump is where (T_n/t_c)^2 +
  // (T_s/c_c)^2 = 1: there the normalised jump lambda = 1 and the tractions are
  // t_c cos(beta), c_c sin(beta) of the ray in normalised space.
  const auto law = make_law("bilinear", simple());
  for (const double beta : {0.0, 0.3, 0.7854, 1.2, 1.5707})
    {
      const double dn = 10e-9 * std::cos(beta), ds = 40e-9 * std::sin(beta);
      PointHistory h  = law->initial(false);
      const auto   t  = law->evaluate(dn * (1 - 1e-9), ds * (1 - 1e-9), 0, h);
      EXPECT_EQ(law->damage(h), 0.0) << beta;
      EXPECT_NEAR(std::pow(t.normal / 10e6, 2) + std::pow(t.shear / 20e6, 2), 1.0, 1e-8) << beta;
      law->evaluate(dn * 1.001, ds * 1.001, 0, h);
      EXPECT_GT(law->damage(h), 0.0) << beta;
    }
}

TEST(Bilinear, AFailureAlongAnyMixityDissipatesItsTriangle)
{
  // Along a ray of mixity cos^2 beta = a^2/lambda^2 the generalised force dPsi/
  // dlambda rises linearly to 2 Psi_1 at lambda = 1 (Psi_1 = (t_c^2/k_t cos^2 +
  // c_c^2/k_s sin^2)/2) and falls linearly to 0 at lambda_f = lambda_fI cos^2 +
  // lambda_fII sin^2: the failure dissipates the triangle, lambda_f Psi_1.
  // G_II given (300 J/m^2: lambda_fII = 2 G_II k_s/c_c^2 = 750) and derived (0:
  // lambda_fII = lambda_fI = 2000, G_II = 2000 * 400 = 800 J/m^2).
  for (const double shear_energy : {300.0, 0.0})
    {
      const auto law = make_law("bilinear", simple(),
                                {{"Shear fracture energy [J/m^2]", std::to_string(shear_energy)}});
      const double lfI = 2000, lfII = shear_energy > 0 ? 2 * shear_energy * 0.5e15 / 4e14 : 2000;
      for (const double beta : {0.0, 0.4, 0.7854, 1.3, 0.5 * M_PI})
        {
          const double c2 = std::pow(std::cos(beta), 2), s2 = 1 - c2;
          const double psi1 = 0.5 * (1e14 / 1e15 * c2 + 4e14 / 0.5e15 * s2);
          const double lf   = lfI * c2 + lfII * s2;
          PointHistory h    = law->initial(false);
          double       n0 = 0, s0 = 0;
          walk(*law, h, n0, s0, 1.001 * lf * 10e-9 * std::cos(beta),
               1.001 * lf * 40e-9 * std::sin(beta), 200000);
          EXPECT_NE(h.broken, intact) << beta;
          EXPECT_EQ(h.broken, c2 >= 0.5 ? failed_in_tension : failed_in_shear) << beta;
          // The trapezoid's corner at the peak: < k Delta^2 of the triangle's
          // lambda_f Psi_1 (1e-6 relative at these steps).
          EXPECT_NEAR(h.dissipated, lf * psi1, 1e-6 * lf * psi1)
            << "G_II " << shear_energy << ", beta " << beta;
        }
    }
}

TEST(Bilinear, UnloadsAndReloadsOnItsSecantWithoutDissipating)
{
  const auto   law = make_law("bilinear", simple());
  PointHistory h   = law->initial(false);
  double       n0 = 0, s0 = 0;
  walk(*law, h, n0, s0, 5e-6, 0);
  const double D = law->damage(h), spent = h.dissipated;
  // Back to zero and up again on (1 - D) k_t: linear, no damage, no dissipation.
  walk(*law, h, n0, s0, 2.5e-6, 0);
  EXPECT_NEAR(law->evaluate(2.5e-6, 0, 0, h).normal, (1 - D) * 1e15 * 2.5e-6, 1e-6);
  walk(*law, h, n0, s0, 0, 0);
  walk(*law, h, n0, s0, 5e-6, 0);
  EXPECT_EQ(law->damage(h), D);
  EXPECT_NEAR(h.dissipated, spent, 1e-12 * spent);
  // Compression is the undamaged penalty.
  walk(*law, h, n0, s0, -1e-9, 0);
  EXPECT_DOUBLE_EQ(law->evaluate(-1e-9, 0, 0, h).normal, -1e6);
}

TEST(Bilinear, AFailedPointSlidesOnCoulombFriction)
{
  const auto   law = make_law("bilinear", simple());
  PointHistory h   = law->initial(true);
  double       n0 = 0, s0 = 0;
  // Pressed by k_t 2 nm = 2 MPa, then slid 1 um: friction 0.6 x 2 MPa once the
  // shear spring has taken the first 1.2 MPa/k_s = 2.4 nm (stick), so the slip
  // dissipates 1.2 MPa x (1 um - 2.4 nm) and keeps 1.2 MPa^2/(2 k_s) stored.
  walk(*law, h, n0, s0, -2e-9, 0, 100);
  const auto t = walk(*law, h, n0, s0, -2e-9, 1e-6, 10000);
  EXPECT_NEAR(t.normal, -2e6, 1e-6);
  EXPECT_NEAR(t.shear, 0.6 * 2e6, 1e-6);
  const double elastic = 0.5 * std::pow(1.2e6, 2) / 0.5e15;
  EXPECT_NEAR(h.dissipated, 1.2e6 * (1e-6 - 1.2e6 / 0.5e15), 1e-9 * 1.2);
  EXPECT_NEAR(law->stored_energy(-2e-9, 1e-6, h), 0.5 * 1e15 * 4e-18 + elastic, 1e-12);
  // Opened: nothing.
  const auto open = walk(*law, h, n0, s0, 1e-6, 1e-6, 100);
  EXPECT_EQ(open.normal, 0.0);
  EXPECT_EQ(open.shear, 0.0);
}

TEST(Bilinear, RefusesWhatItCannotRepresent)
{
  auto no_cohesion     = simple();
  no_cohesion.cohesion = 0;
  EXPECT_THROW(make_law("bilinear", no_cohesion), std::invalid_argument);
  auto brittle            = simple(); // G_f below the peak's elastic t_c^2/(2 k_t) = 0.05
  brittle.fracture_energy = 0.04;
  try
    {
      make_law("bilinear", brittle);
      FAIL() << "G_f below the elastic energy at the peak must be refused";
    }
  catch (const std::invalid_argument &e)
    {
      EXPECT_NE(std::string(e.what()).find("Fracture energy"), std::string::npos) << e.what();
    }
  EXPECT_THROW(make_law("bilinear", simple(), {{"Shear fracture energy [J/m^2]", "0.1"}}),
               std::invalid_argument);
  // The final opening instead of G_f: G_I = t_c delta_f/2.
  auto by_opening             = simple();
  by_opening.fracture_energy  = 0;
  by_opening.ultimate_opening = 20e-6;
  EXPECT_DOUBLE_EQ(make_law("bilinear", by_opening)->fracture_energy(), 100);
}
