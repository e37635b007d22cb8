// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// The rate-dependent laws RD-P and RD-F (thesis chapter 8, spec §4) on their own:
// Eq 8-11/8-12's multiplier against hand values, the pole guard, RI as the
// reference speeds go to infinity, D monotone while delta'_ut moves, and the
// energy of an opening at constant speed against the area under the curve the
// equations give for that speed. (The generic law tests, law_registry_test.cc,
// run on both laws as registered.)
#include <cfm/laws/law.h>
#include <cfm/laws/rate_dependent.h>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

using namespace cfm::laws;

namespace
{
  constexpr double e = 2.718281828459045;

  /// R6's PMMA interface (reference-cases.md): t_c = c_c = 75 MPa, phi_c = 0,
  /// k_t 5.83e5, k_s 2.89e5 MPa/mm, delta_ut 7.54 um.
  CohesiveProperties pmma()
  {
    CohesiveProperties c;
    c.normal_stiffness = 5.83e14;
    c.shear_stiffness  = 2.89e14;
    c.tensile_strength = 75e6;
    c.cohesion         = 75e6;
    c.friction_angle   = 0;
    c.ultimate_opening = 7.54e-6;
    return c;
  }

  std::map<std::string, std::string> rates(const double r_delta, const double eta,
                                           const double r_t = 2, const double xi = 0.2)
  {
    return {{"Opening rate reference r_delta [m/s]", std::to_string(r_delta)},
            {"Opening rate exponent eta", std::to_string(eta)},
            {"Strength rate reference r_t [m/s]", std::to_string(r_t)},
            {"Strength rate exponent xi", std::to_string(xi)}};
  }

  std::map<std::string, std::string> opening_only(const double r_delta, const double eta)
  {
    auto r = rates(r_delta, eta);
    r.erase("Strength rate reference r_t [m/s]");
    r.erase("Strength rate exponent xi");
    return r;
  }

  /// A pure opening at constant speed v in steps of dt until the point fails;
  /// returns the trapezoidal area under the traction-opening curve.
  double open_at_speed(const Law &law, PointHistory &h, const double v, const double dt,
                       double *peak = nullptr)
  {
    double area = 0, previous_t = 0, previous_d = 0;
    for (int i = 1; i < 100000000 && !h.broken; ++i)
      {
        const double d = v * dt * i;
        const double t = law.evaluate(d, 0.0, dt, h).normal;
        area += 0.5 * (t + previous_t) * (d - previous_d);
        previous_t = t, previous_d = d;
        if (peak)
          *peak = std::max(*peak, t);
      }
    return area;
  }
} // namespace

TEST(RateDependent, MultiplierAgainstHandValues)
{
  // pow_vectorizable: a few ulp of the bracket (vector_exp_test.cc), hence 4 ulp of
  // the multiplier's size below where an exact decimal is expected.
  const double ulp = std::numeric_limits<double>::epsilon();
  // Eq 8-11, alpha = 0.75: rate 4, r 10 -> 4/(10 - 1) = 4/9; (4/9)^1.5 = 8/27.
  EXPECT_NEAR(rate_multiplier(4, 10, 1.5, 0.75, 100), 1 + 8.0 / 27, 4 * ulp);
  // (4/9)^0.5 = 2/3.
  EXPECT_NEAR(rate_multiplier(4, 10, 0.5, 0.75, 100), 1 + 2.0 / 3, 4 * ulp);
  // rate 2, r 2.5, eta 1: 2/(2.5 - 0.5) = 1 -> 2.
  EXPECT_NEAR(rate_multiplier(2, 2.5, 1, 0.75, 100), 2.0, 4 * 2 * ulp);
  // alpha = 1: no pole, 1 + rate/r.
  EXPECT_NEAR(rate_multiplier(30, 10, 1, 1.0, 100), 4.0, 4 * 4 * ulp);
  // Closing or at rest: no rate effect (spec §4).
  EXPECT_EQ(rate_multiplier(-5, 10, 1.5, 0.75, 100), 1.0);
  EXPECT_EQ(rate_multiplier(0, 10, 1.5, 0.75, 100), 1.0);
}

TEST(RateDependent, PoleGuardCapsAndCounts)
{
  // The pole of r = 9, alpha = 0.75 is at 36 m/s: at and above it, the cap.
  EXPECT_EQ(rate_multiplier(36, 9, 1.5, 0.75, 50), 50.0);
  EXPECT_EQ(rate_multiplier(80, 9, 1.5, 0.75, 50), 50.0);
  // Just below it the bracket is huge: capped too. (35.9: 35.9/0.025 = 1436.)
  EXPECT_EQ(rate_multiplier(35.9, 9, 1.5, 0.75, 50), 50.0);
  // Below the cap: not counted. 18 m/s: 18/4.5 = 4, 4^1.5 = 8.
  EXPECT_NEAR(rate_multiplier(18, 9, 1.5, 0.75, 50), 9.0, 1e-14);
  EXPECT_LT(rate_multiplier(18, 9, 1.5, 0.75, 50), 50.0);

  // The law counts the capped steps per point: opening at 50 m/s (above RD-P's
  // pole at 36 m/s), every softening step is capped and delta_fin = cap delta_ut.
  auto law = make_law("RD-P", pmma(), {{"Rate multiplier cap", "20"}});
  PointHistory h = law->initial(false);
  open_at_speed(*law, h, 50, 1e-10);
  EXPECT_EQ(h.broken, failed_in_tension);
  const double softening_steps =
    (20 * 7.54e-6 - e * 75e6 / 5.83e14) / (50 * 1e-10); // from delta_ct to 20 delta_ut
  EXPECT_NEAR(h.field[rd_cap_hits], softening_steps, 2.0);
  EXPECT_NEAR(h.field[rd_max_opening], 20 * 7.54e-6, 50 * 1e-10);
}

TEST(RateDependent, ReduceToRateIndependentAsReferenceSpeedsGrow)
{
  // With r_delta = r_t = 1e100 the multipliers are 1 + 1e-100^eta: RD-P and RD-F
  // must be RI on any path (open, closed, damaged, broken, friction), to rounding.
  // RD-F enters softening at the peak (t'_c, delta'_ct) = (t_c, delta_ct) exactly,
  // so it is RI there too.
  auto props        = pmma();
  props.friction_angle = 0.5;
  const auto ri     = make_law("RI", props);
  const auto rd_p   = make_law("RD-P", props, opening_only(1e100, 1.5));
  const auto rd_f   = make_law("RD-F", props, rates(1e100, 1.5, 1e100, 0.2));
  const double dct  = e * 75e6 / 5.83e14;
  for (const auto *law : {rd_p.get(), rd_f.get()})
    {
      std::mt19937                           rng(17);
      std::uniform_real_distribution<double> u(0, 1);
      double worst_t = 0, worst_e = 0, t_scale = 75e6;
      std::size_t damaged = 0, broken = 0;
      for (int path = 0; path < 40; ++path)
        {
          PointHistory hr = ri->initial(false), hd = law->initial(false);
          double       dn = 0, ds = 0;
          for (int leg = 0; leg < 12; ++leg)
            {
              const double n1 = (-1.0 + 8.0 * u(rng)) * dct, s1 = (-4.0 + 8.0 * u(rng)) * dct;
              const double n0 = dn, s0 = ds;
              for (int k = 1; k <= 400; ++k)
                {
                  dn = n0 + (n1 - n0) * k / 400, ds = s0 + (s1 - s0) * k / 400;
                  const Traction a = ri->evaluate(dn, ds, 1e-9, hr);
                  const Traction b = law->evaluate(dn, ds, 1e-9, hd);
                  worst_t = std::max({worst_t, std::abs(a.normal - b.normal) / t_scale,
                                      std::abs(a.shear - b.shear) / t_scale});
                  ASSERT_EQ(hr.broken, hd.broken) << law->name() << " path " << path;
                  ASSERT_NEAR(ri->damage(hr), law->damage(hd), 1e-12);
                  worst_e = std::max({worst_e,
                                      std::abs(hr.dissipated - hd.dissipated) / 1e3,
                                      std::abs(ri->stored_energy(dn, ds, hr) -
                                               law->stored_energy(dn, ds, hd)) / 1e3});
                }
              damaged += ri->damage(hr) > 0 && !hr.broken;
              broken += hr.broken != 0;
            }
        }
      std::printf("%s vs RI: traction %.2e of t_c, energy %.2e of 1e3 J/m^2; %zu damaged, "
                  "%zu broken leg ends\n", law->name().c_str(), worst_t, worst_e, damaged, broken);
      EXPECT_GT(damaged, 20u);
      EXPECT_GT(broken, 20u);
      // Rounding: the laws compute the same formulas in another order.
      EXPECT_LT(worst_t, 1e-10) << law->name();
      EXPECT_LT(worst_e, 1e-10) << law->name();
    }
}

TEST(RateDependent, DamageStaysMonotoneWhileTheUltimateOpeningMoves)
{
  // RD-P driven into softening fast (delta'_ut large), then slower, then fast
  // again: D = max(D, (delta_max - delta_ct)/(delta'_ut - delta_ct)) only while the
  // point loads its envelope, never less than before; inside the envelope the
  // point unloads and reloads on its secant with D fixed (thesis 5.1.1).
  auto         law = make_law("RD-P", pmma(), opening_only(9, 1.5));
  const double dct = e * 75e6 / 5.83e14, dut = 7.54e-6, dt = 1e-9;
  PointHistory h   = law->initial(false);
  double       d = 0, previous_D = 0, largest_formula = 0;
  auto         step_to = [&](const double speed, const double until) {
    while (speed > 0 ? d < until : d > until)
      {
        const double before = h.field[rd_max_opening];
        d += speed * dt;
        law->evaluate(d, 0.0, dt, h);
        const double D = law->damage(h);
        ASSERT_GE(D, previous_D) << "at delta " << d;
        if (h.broken)
          ASSERT_EQ(D, 1.0);
        else if (h.field[rd_max_opening] > before && d > dct)
          {
            // On the envelope: the formula with this step's delta'_ut.
            const double ult = dut * rate_multiplier(speed, 9, 1.5, 0.75, 100);
            largest_formula  = std::max(largest_formula, (d - dct) / (ult - dct));
            ASSERT_NEAR(D, largest_formula, 1e-9) << "at delta " << d;
          }
        else
          ASSERT_EQ(D, previous_D) << "inside the envelope D moved, delta " << d;
        previous_D = D;
      }
  };
  step_to(20, 3 * dut);      // fast: delta'_ut = dut (1 + (20/4)^1.5) = 12.2 dut
  const double D_fast = law->damage(h);
  step_to(1, 4 * dut);       // slow: the formula jumps up (delta'_ut ~ 1.04 dut): D ~ 1
  EXPECT_TRUE(h.broken) << "slowed down past the slow delta'_ut, the point must fail";
  EXPECT_GT(D_fast, 0.1);

  // Unloading then reloading inside the envelope: D constant, traction on the
  // secant t_c(1 - D)/delta_max delta.
  PointHistory g = law->initial(false);
  h              = g;
  d = 0, previous_D = 0, largest_formula = 0;
  step_to(20, 2 * dut);
  const double D_now = law->damage(h), dmax = h.field[rd_max_opening];
  step_to(-5, dut);
  step_to(5, 1.5 * dut);
  EXPECT_EQ(law->damage(h), D_now);
  const Traction t = law->evaluate(d, 0.0, dt, h);
  EXPECT_NEAR(t.normal, 75e6 * (1 - D_now) / dmax * d, 1e-9 * 75e6);
}

TEST(RateDependent, EnergyAtConstantSpeedIsTheAreaUnderItsCurve)
{
  // At a constant opening speed v the multipliers are constant (after the first
  // step, which measures no rate), so the curves of Eq 8-13 and 8-15 are known:
  //  RD-P: the static hardening to delta_ct, then the line to (delta'_ut, 0):
  //        G = t_c delta_ct (e - 2) + t_c (delta'_ut - delta_ct)/2;
  //  RD-F: k_t x exp(-x/c) to its peak c = delta'_ct = e t'_c/k_t, then the line
  //        from (c, t'_c) to (delta'_ut, 0): G = k_t c^2 (1 - 2/e) + t'_c (delta'_ut - c)/2.
  // The point dissipates G (its books: the trapezoidal area under what it did)
  // and fails at delta'_ut. Tolerances: 1e5 steps an opening, the trapezoid's
  // O(step^2) at the kinks and the first step's missing rate, 1e-5 relative.
  const double kt = 5.83e14, tc = 75e6, dct = e * tc / kt, dut = 7.54e-6;
  for (const double v : {0.5, 3.0, 12.0})
    {
      const double ult    = dut * rate_multiplier(v, 9, 1.5, 0.75, 100);
      const double dt     = ult / v / 1e5;
      {
        auto         law  = make_law("RD-P", pmma(), opening_only(9, 1.5));
        PointHistory h    = law->initial(false);
        const double area = open_at_speed(*law, h, v, dt);
        const double G    = tc * dct * (e - 2) + 0.5 * tc * (ult - dct);
        std::printf("RD-P at %4.1f m/s: G %.2f J/m^2 (static %.2f), dissipated %.2f, area %.2f\n",
                    v, G, law->fracture_energy(), h.dissipated, area);
        EXPECT_NEAR(h.dissipated, G, 1e-5 * G) << v;
        EXPECT_NEAR(area, G, 1e-5 * G) << v;
        EXPECT_NEAR(h.field[rd_max_opening], ult, 2 * v * dt) << "delta_fin at " << v;
        EXPECT_EQ(h.field[rd_cap_hits], 0.0);
      }
      {
        auto         law  = make_law("RD-F", pmma(), rates(9, 1.5, 2, 0.2));
        PointHistory h    = law->initial(false);
        double       peak = 0;
        const double area = open_at_speed(*law, h, v, dt, &peak);
        const double m_t  = rate_multiplier(v, 2, 0.2, 0.75, 100);
        const double c = dct * m_t, t_peak = tc * m_t;
        const double G = kt * c * c * (1 - 2 / e) + 0.5 * t_peak * (ult - c);
        std::printf("RD-F at %4.1f m/s: t'_c %.1f MPa (peak seen %.1f), G %.2f J/m^2, "
                    "dissipated %.2f, area %.2f\n", v, t_peak / 1e6, peak / 1e6, G, h.dissipated,
                    area);
        if (v < 8) // below r_t/(1 - alpha) = 8 m/s
          {
            EXPECT_NEAR(h.dissipated, G, 1e-5 * G) << v;
            EXPECT_NEAR(area, G, 1e-5 * G) << v;
            EXPECT_NEAR(peak, t_peak, 1e-6 * t_peak) << v;
            EXPECT_EQ(h.field[rd_cap_hits], 0.0);
          }
        else // past the strength pole: t'_c capped at 100 t_c in every hardening step
          {
            EXPECT_GT(h.field[rd_cap_hits], 0.0);
            EXPECT_NEAR(h.dissipated, area, 1e-5 * area);
          }
      }
    }
}

TEST(RateDependent, TangentNeverExceedsTheStableStepStiffness)
{
  // The stable step uses max_stiffness() = max(k_t, k_s). RD-F raises the
  // hardening curve k_t x exp(-x/c) (slope at most k_t, at x = 0, for any c) and
  // its secants t_max/delta_cri = k_t/e: the bound must hold at every speed.
  for (const double v : {0.0, 0.01, 0.3, 2.0, 6.0, 7.9, 20.0})
    {
      auto         law = make_law("RD-F", pmma(), rates(9, 1.5, 2, 0.2));
      PointHistory h   = law->initial(false);
      const double dt = 1e-10, step = std::max(v, 0.01) * dt;
      double       previous_t = 0, worst = 0;
      for (int i = 1; i < 2000000 && !h.broken; ++i)
        {
          const double t = law->evaluate(step * i, 0.0, v > 0 ? dt : 0.0, h).normal;
          // From the third step on: the first measures no rate, the second jumps
          // to v, and the traction's jump with the rate is not a stiffness.
          if (i > 2)
            worst = std::max(worst, (t - previous_t) / step);
          previous_t     = t;
        }
      EXPECT_LE(worst, law->max_stiffness() * (1 + 1e-9)) << "speed " << v;
    }
}

TEST(RateDependent, RateRelaxationTimeLagsTheStepRate)
{
  // `Opening rate relaxation time` tau: the law responds to the step's rate seen
  // through tau r' + r = step rate, integrated backward. Opening at constant v from
  // rest, the first step measures no rate (rate 0) and every later one v, so after
  // k steps the rate the law keeps is r_k = v (1 - q^(k-1)), q = tau/(tau + dt),
  // to round-off (1e-12 relative). tau = 0 keeps the step's own rate exactly (the
  // spec's literal Eq 8-3), checked bit for bit against the law without the entry:
  // the default `auto`, which a run resolves from its step (rate_step_check.h), acts
  // as 0 until then.
  const double v = 0.8, dt = 1e-9, tau = 25 * dt, q = tau / (tau + dt);
  for (const char *name : {"RD-P", "RD-F"})
    {
      auto params = rates(9, 1.5);
      if (std::string(name) == "RD-P")
        params = opening_only(9, 1.5);
      auto lagged = params;
      lagged["Opening rate relaxation time [s]"] = "2.5e-8";
      auto         law = make_law(name, pmma(), lagged);
      auto         literal = make_law(name, pmma(), params);
      auto         zero    = params;
      zero["Opening rate relaxation time [s]"] = "0";
      auto         literal0 = make_law(name, pmma(), zero);
      PointHistory h = law->initial(false), g = literal->initial(false), g0 = literal0->initial(false);
      for (int k = 1; k <= 60; ++k) // 48 nm: hardening still (delta_ct = 0.35 um)
        {
          const double d = v * dt * k;
          law->evaluate(d, 0.0, dt, h);
          const auto t  = literal->evaluate(d, 0.0, dt, g);
          const auto t0 = literal0->evaluate(d, 0.0, dt, g0);
          const double expected = v * (1 - std::pow(q, k - 1));
          EXPECT_NEAR(h.field[rd_opening_rate], expected, 1e-12 * v) << name << " step " << k;
          EXPECT_EQ(t.normal, t0.normal) << name;
          EXPECT_EQ(g.field[rd_opening_rate], g0.field[rd_opening_rate]) << name;
          EXPECT_NEAR(g.field[rd_opening_rate], k == 1 ? 0.0 : v, 1e-9 * v) << name;
        }
    }
  EXPECT_THROW(make_law("RD-F", pmma(), {{"Opening rate relaxation time [s]", "-1"}}),
               std::exception);
}
