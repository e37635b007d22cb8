// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// What every registered interface law must do (laws/law.h), run on each of them:
// its vector kernel and its scalar form agree, the energy books close on random
// paths, damage never decreases and a full opening dissipates its fracture energy.
// (A kernel sees only the jump in its edge's frame, law.h PointBlock: that turning
// the edge turns the force is the solver's, tests/verification/rotation_test.cc.)
// A new law that registers itself is tested here without a line added.
#include <cfm/laws/cfm_law.h>
#include <cfm/laws/law.h>
#include <cfm/laws/mixed_mode_potential.h>

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace cfm::laws;

namespace
{
  /// Augig-granite-like properties (Table 6-7) with k_s = k_t, where the
  /// thesis's law as printed is energy-consistent too.
  CohesiveProperties granite()
  {
    CohesiveProperties c;
    c.normal_stiffness = 1.95e15;
    c.shear_stiffness  = 1.95e15;
    c.tensile_strength = 24.15e6;
    c.cohesion         = 74.57e6;
    c.friction_angle   = 48.76 * M_PI / 180;
    c.ultimate_opening = ultimate_opening_from_fracture_energy(436, 24.15e6, 1.95e15);
    c.fracture_energy  = 436; // what a law with another softening curve reads
    return c;
  }

  struct Case
  {
    std::string                        label;
    std::shared_ptr<const Law>         law;
  };

  /// Every registered law with its defaults, plus the variants its entries select.
  std::vector<Case> every_law()
  {
    std::vector<Case> cases;
    for (const auto *r : registered_laws())
      cases.push_back({r->name, make_law(r->name, granite())});
    cases.push_back({"RI, Mixed mode = potential",
                     make_law("RI", granite(), {{"Mixed mode", "potential"}})});
    auto orthotropic            = granite();
    orthotropic.shear_stiffness = 0.3 * orthotropic.normal_stiffness;
    cases.push_back({"RI, Open shear stiffness = k_s, k_s = 0.3 k_t",
                     make_law("RI", orthotropic, {{"Open shear stiffness", "k_s"}})});
    return cases;
  }

  /// The jump scale of a law: a few critical openings.
  double scale(const Law &law)
  {
    const auto c = law.properties();
    return c.tensile_strength > 0 ? std::exp(1.0) * c.tensile_strength / c.normal_stiffness :
                                    1e-6;
  }

  /// n points with their jumps (delta_n, delta_s) and a state advanced along a
  /// random history, for the kernel tests.
  struct Block
  {
    std::size_t                n;
    std::vector<unsigned>      point_law;
    std::vector<double>        jump, area, traction;
    std::vector<double>        values; // n_fields x n
    std::vector<unsigned char> broken;
    std::vector<double>        dissipated;

    /// Every point in law's initial state.
    Block(const std::size_t n_points, const unsigned n_fields, const Law &law)
      : n(n_points), point_law(n, 0), jump(2 * n, 0.0), area(n / 2, 1e-4), traction(2 * n, 0.0),
        values(std::max(1u, n_fields) * n, 0.0), broken(n, 0), dissipated(n, 0.0)
    {
      const PointHistory h = law.initial(false);
      for (std::size_t p = 0; p < n; ++p)
        for (unsigned k = 0; k < n_fields; ++k)
          values[k * n + p] = h.field[k];
    }

    PointBlock view(const unsigned n_fields)
    {
      PointBlock b{};
      b.begin = 0, b.end = n;
      b.point_law = point_law.data(), b.jump = jump.data(), b.area = area.data();
      b.dt = 1e-8;
      for (unsigned k = 0; k < n_fields; ++k)
        b.state.field[k] = values.data() + k * n;
      b.state.broken = broken.data(), b.state.dissipated = dissipated.data();
      b.traction = traction.data();
      return b;
    }
  };
} // namespace

TEST(LawRegistry, HasTheLawsTheScenesUse)
{
  EXPECT_NE(find_law("RI"), nullptr);
  EXPECT_NE(find_law("elastic"), nullptr);
  EXPECT_THROW(make_law("no such law", granite()), std::invalid_argument);
  EXPECT_THROW(make_law("RI", granite(), {{"no such entry", "1"}}), std::invalid_argument);
  try
    {
      make_law("RI", granite(), {{"Mixed mode", "potential"}, {"Open shear stiffness", "k_s"}});
      FAIL() << "the potential with open shear on k_s must be refused";
    }
  catch (const std::invalid_argument &e)
    {
      EXPECT_NE(std::string(e.what()).find("Mixed mode"), std::string::npos) << e.what();
    }
}

TEST(LawRegistry, VectorKernelEqualsTheScalarLaw)
{
  // 512 points (one kernel block) driven along the same random paths twice: once
  // through the vector kernel (common path, scalar law for flagged points), once
  // with every point through the scalar law. Both run one point function: equal
  // to round-off at every step, with points on and off the common path.
  for (const auto &c : every_law())
    {
      const Law     &law = *c.law;
      const unsigned nf  = unsigned(law.history_fields().size());
      const auto     kernel = law.kernel({&law});
      constexpr std::size_t n = kernel_block;
      Block          vec(n, nf, law), sca(n, nf, law);
      std::mt19937   rng(11);
      std::uniform_real_distribution<double> unit(-1, 1);
      const double d = scale(law);
      double       worst_traction = 0, worst_state = 0, traction_scale = 0;
      std::size_t  flagged_steps = 0;
      for (int step = 0; step < 200; ++step)
        {
          for (std::size_t i = 0; i < vec.jump.size(); ++i)
            vec.jump[i] = sca.jump[i] = sca.jump[i] + 0.3 * d * unit(rng);
          auto bv = vec.view(nf), bs = sca.view(nf);
          kernel->run(bv, false, nullptr);
          double stored = 0;
          kernel->run(bs, true, &stored);
          for (std::size_t i = 0; i < vec.traction.size(); ++i)
            {
              traction_scale = std::max(traction_scale, std::abs(sca.traction[i]));
              worst_traction = std::max(worst_traction, std::abs(vec.traction[i] - sca.traction[i]));
            }
          // Each field against its largest magnitude in the block: a rate law's
          // opening rate is a difference of nearly equal openings over dt, where
          // the vector and scalar forms' rounding (fused multiply-adds) differ.
          for (unsigned k = 0; k < nf; ++k)
            {
              double size = d;
              for (std::size_t p = 0; p < n; ++p)
                size = std::max(size, std::abs(sca.values[k * n + p]));
              for (std::size_t p = 0; p < n; ++p)
                worst_state = std::max(worst_state,
                                       std::abs(vec.values[k * n + p] - sca.values[k * n + p]) / size);
            }
          for (std::size_t p = 0; p < n; ++p)
            {
              ASSERT_EQ(vec.broken[p], sca.broken[p]) << c.label << " point " << p;
              ASSERT_NEAR(vec.dissipated[p], sca.dissipated[p],
                          1e-9 * (std::abs(sca.dissipated[p]) + 1e-3));
            }
          std::size_t off_common = 0; // damaged or broken: the scalar law ran
          for (std::size_t p = 0; p < n; ++p)
            {
              PointHistory h;
              for (unsigned k = 0; k < nf; ++k)
                h.field[k] = sca.values[k * n + p];
              h.broken = sca.broken[p];
              off_common += law.damage(h) > 0;
            }
          flagged_steps += off_common > 0;
        }
      std::printf("%s: max |traction difference| %.2e of %.2e Pa, state %.2e\n", c.label.c_str(),
                  worst_traction, traction_scale, worst_state);
      EXPECT_LE(worst_traction, 1e-12 * traction_scale) << c.label;
      EXPECT_LE(worst_state, 1e-12) << c.label;
      if (law.can_break())
        {
          EXPECT_GT(flagged_steps, 0u) << c.label << ": no point left the common path";
        }
    }
}

TEST(LawRegistry, EnergyBooksCloseOnRandomPaths)
{
  // Random legs through every state (intact, damaged, broken; open and closed),
  // each walked in 2000 steps: the trapezoidal work of the traction (what central
  // differences integrate) equals stored + dissipated. A law that declares an
  // energy caveat (the thesis's law where its open and closed shear curves differ
  // at delta_n = 0) must show it; the others close their books.
  std::vector<Case> cases = every_law();
  auto consistent = granite(); // the thesis's law meets at delta_n = 0: c_c = t_c, k_s = k_t
  consistent.cohesion = consistent.tensile_strength;
  cases.push_back({"RI, c_c = t_c", make_law("RI", consistent)});
  for (const auto &c : cases)
    {
      const Law   &law = *c.law;
      const auto   pr  = law.properties();
      const double dct = scale(law);
      const double dcs = pr.cohesion > 0 ? std::exp(1.0) * pr.cohesion / pr.shear_stiffness : dct;
      std::mt19937 rng(5);
      std::uniform_real_distribution<double> u(0, 1);
      double worst = 0;
      for (int path = 0; path < 20; ++path)
        {
          PointHistory h = law.initial(false);
          double       dn = 0, ds = 0, work = 0, largest = 1e-300;
          Traction     t{0, 0};
          for (int leg = 0; leg < 30; ++leg)
            {
              const double n1 = (-0.5 + 3.5 * u(rng)) * dct, s1 = (-2.0 + 4.0 * u(rng)) * dcs;
              const double n0 = dn, s0 = ds;
              for (int k = 1; k <= 2000; ++k)
                {
                  const double dn1 = n0 + (n1 - n0) * k / 2000, ds1 = s0 + (s1 - s0) * k / 2000;
                  const Traction t1 = law.evaluate(dn1, ds1, 1e-8, h);
                  work += 0.5 * ((t.normal + t1.normal) * (dn1 - dn) +
                                 (t.shear + t1.shear) * (ds1 - ds));
                  dn = dn1, ds = ds1, t = t1;
                }
              const double books = law.stored_energy(dn, ds, h) + h.dissipated;
              largest = std::max({largest, std::abs(work), books});
              worst   = std::max(worst, std::abs(work - books) / largest);
            }
        }
      const bool caveat = !law.energy_caveat().empty();
      std::printf("%s: worst |W - (stored + dissipated)| / W = %.2e%s\n", c.label.c_str(), worst,
                  caveat ? " (declares an energy caveat)" : "");
      // The trapezoid's error at the kinks of the response (delta_n = 0, onset of
      // damage), O(step^2): the potential's own test measured 2.5e-6 with 4000
      // steps a leg; 1e-4 with 2000 keeps a margin and separates a wrong booking,
      // which is O(1) of a branch's energy.
      if (caveat)
        {
          EXPECT_GT(worst, 1e-3) << c.label << ": declares a caveat its books do not show";
        }
      else
        {
          EXPECT_LT(worst, 1e-4) << c.label;
        }
    }
}

TEST(LawRegistry, DamageNeverDecreases)
{
  for (const auto &c : every_law())
    {
      const Law &law = *c.law;
      const double d = scale(law);
      std::mt19937 rng(3);
      std::uniform_real_distribution<double> step(-0.6 * d, 0.6 * d);
      for (int path = 0; path < 200; ++path)
        {
          PointHistory h = law.initial(false);
          double       dn = 0, ds = 0, previous = 0;
          for (int i = 0; i < 300; ++i)
            {
              dn += step(rng), ds += step(rng);
              law.evaluate(dn, ds, 1e-8, h);
              const double D = law.damage(h);
              ASSERT_GE(D, previous) << c.label << " path " << path << " step " << i;
              // A rate law books the overstress as the scheme integrates it, by the
              // trapezoid: a step that reverses the opening still carries the old,
              // raised traction and gives some back, O(step) of the overstress. On
              // these legs (steps of 0.6 delta_ct at 1e-8 s, rates of metres per
              // second; a simulation's steps are 1e3-1e4 times smaller) RD-F dipped
              // to -7.3 % of t_c delta_ct; the bound is 10 %. (At constant speed the
              // rate laws' dissipation is checked exactly, rate_dependent_test.cc.)
              const double floor =
                law.rate_dependent() ? -0.1 * law.properties().tensile_strength * d : 0.0;
              ASSERT_GE(h.dissipated, floor) << c.label;
              ASSERT_LE(D, 1.0) << c.label;
              previous = D;
            }
        }
    }
}

TEST(LawRegistry, FullOpeningDissipatesTheFractureEnergy)
{
  for (const auto &c : every_law())
    {
      const Law &law = *c.law;
      if (!law.can_break())
        continue;
      // dt = 0: a static evaluation, no rate effect (a rate law's own test opens
      // it at given speeds).
      PointHistory h     = law.initial(false);
      const double d_ut  = law.properties().ultimate_opening;
      for (int i = 1; i <= 20000; ++i)
        law.evaluate(1.01 * d_ut * i / 20000, 0.0, 0.0, h);
      EXPECT_EQ(h.broken, failed_in_tension) << c.label;
      EXPECT_EQ(law.damage(h), 1.0) << c.label;
      // Eq 5-11 (or the law's G_f) with the law's parameters: to rounding where
      // the law books the tensile part as a function of delta_max (the thesis's),
      // to the step's trapezoid where it books it step by step: 1.2e-8 for the
      // potential, whose curve is smooth; a law with a corner (bilinear's peak)
      // misses up to k Delta^2/2 there, Delta the step (here 5.3e-4 J/m^2 of the
      // bound's 3.2e-3: 1.2e-6 of G_f).
      const double step   = 1.01 * d_ut / 20000;
      const double corner = 0.5 * law.max_stiffness() * step * step;
      EXPECT_NEAR(h.dissipated, law.fracture_energy(),
                  std::max(1e-7 * law.fracture_energy(), corner))
        << c.label;
      EXPECT_NEAR(law.fracture_energy(), 436.0, 1e-9 * 436) << c.label;
    }
}

namespace
{
  /// A point as the common paths see it, over an InterfaceHistory (the general
  /// laws' own state), so that both can be run from one state.
  struct TestPoint
  {
    static constexpr bool full = true;
    double                delta_n, delta_s;
    InterfaceHistory      h;
    double                tn = 0, ts = 0;
    bool          common(const bool ok) const { return ok; }
    unsigned char broken() const { return h.broken; }
    void          traction(const double n, const double s) { tn = n, ts = s; }
    double       &slot(const unsigned k)
    {
      return k == max_opening_field    ? h.max_opening :
             k == shear_traction_field ? h.shear_traction :
             k == previous_slip_field  ? h.previous_slip :
                                         h.previous_opening;
    }
    double get(const unsigned k) { return slot(k); }
    void   set(const unsigned k, const double x) { slot(k) = x; }
  };
} // namespace

TEST(LawRegistry, CommonPathsEqualTheGeneralLaws)
{
  // The common paths (what the vector kernels run) against the general laws,
  // which are complete on their own (evaluate_general, evaluate_mixed_mode_
  // potential): the same traction and history wherever a common path says it
  // holds, from random intact states. Independent of the kernels, which run the
  // common path in both of their forms.
  for (const bool potential : {false, true})
    for (const bool orthotropic : {false, true})
      {
        if (potential && orthotropic)
          continue;
        CfmLawParameters p{};
        p.normal_stiffness     = 1.95e15;
        p.shear_stiffness      = 0.3e15;
        p.tensile_strength     = 24.15e6;
        p.cohesion             = 40e6;
        p.friction_angle       = 0.8;
        p.ultimate_opening     = ultimate_opening_from_fracture_energy(436, 24.15e6, 1.95e15);
        p.mixed_mode_potential = potential;
        p.orthotropic_tension  = orthotropic;
        p.finalize();
        std::mt19937                           rng(21);
        std::uniform_real_distribution<double> u(-1.2, 1.2), f(0, 1);
        unsigned                               held = 0, not_held = 0;
        for (int trial = 0; trial < 20000; ++trial)
          {
            InterfaceHistory h;
            h.max_opening    = f(rng) * 1.1 * p.critical_opening;
            h.previous_slip  = u(rng) * p.critical_slip;
            h.shear_traction = 1e6 * u(rng);
            h.previous_opening = u(rng) * p.critical_opening;
            TestPoint pt{u(rng) * p.critical_opening, u(rng) * p.critical_slip, h};
            const bool ok = potential ? potential_common_path(p, pt) : thesis_common_path(p, pt);
            if (!ok)
              {
                ++not_held;
                continue;
              }
            ++held;
            InterfaceHistory g = h;
            const Traction   t = potential ? evaluate_mixed_mode_potential(p, pt.delta_n, pt.delta_s, g) :
                                             evaluate_general(p, pt.delta_n, pt.delta_s, g);
            const double scale = p.tensile_strength + p.cohesion;
            ASSERT_NEAR(pt.tn, t.normal, 1e-12 * scale) << "trial " << trial;
            ASSERT_NEAR(pt.ts, t.shear, 1e-12 * scale) << "trial " << trial;
            // delta_eff or lambda by the same expression; the compiler may contract
            // it into fused multiply-adds differently in the two places.
            ASSERT_NEAR(pt.h.max_opening, g.max_opening, 1e-14 * p.critical_opening);
            ASSERT_NEAR(pt.h.shear_traction, g.shear_traction, 1e-12 * scale);
            ASSERT_EQ(pt.h.previous_slip, g.previous_slip);
            ASSERT_EQ(g.broken, 0);
            ASSERT_EQ(g.shear_dissipated, 0.0); // the common path is reversible
            if (potential)
              {
                ASSERT_EQ(pt.h.previous_opening, g.previous_opening);
              }
          }
        // Both outcomes visited, or the comparison proves nothing.
        EXPECT_GT(held, 1000u);
        EXPECT_GT(not_held, 1000u);
      }
}
