// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// The vector kernels of an ordinary step (common path of the law, plain cells)
// against the general scalar code that a measured step runs (the scalar law, the
// per-node update): the same run, stepped with step(false) and with step(true),
// must stay together to round-off while every branch of the law is visited.
#include "../support/run_helpers.h"
#include "../support/test_meshes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <string>

using namespace cfm;

namespace
{
  struct Branches
  {
    unsigned damaged = 0, broken_tension = 0, broken_shear = 0, friction = 0;
  };

  Branches count_branches(const model::Model &model, const dynamics::ExplicitSolver &solver)
  {
    Branches b;
    for (std::size_t p = 0; p < model.n_interface_points; ++p)
      {
        const auto h = solver.history(p);
        b.damaged += !h.broken && model.laws[model.point_law[p]]->damage(h) > 0;
        b.broken_tension += h.broken == 1;
        b.broken_shear += h.broken == 2;
        b.friction += h.broken && h.field[laws::shear_traction_field] != 0;
      }
    return b;
  }

  /// potential: the laws use `Mixed mode = potential` (its own kernel); with two
  /// materials the third law stays the thesis's, with its own kernel beside the
  /// potential's (runs of points of one law type per block).
  /// rate_law: "RD-P" or "RD-F" on the one material instead of the thesis's law,
  /// with a rate relaxation time of ~3 steps (the filtered rate's code runs too),
  /// RD-F's strength exponent xi; tolerance: see the checks at the end.
  void compare(const bool body_force_and_damping, const bool two_materials = false,
               const bool potential = false, const char *rate_law = nullptr,
               const char *xi = "1", const double tolerance = 1e-9, const bool striped = false)
  {
    constexpr double E = 10e9, rho = 2500, h = 0.01, thickness = 0.01;
    // Two materials (a stiffer right half, its own laws): the kernels' per-cell
    // elasticity and per-point law lookups instead of the single-material ones.
    const auto mesh = test::rectangle(24, 12, 24 * h, 12 * h, true, [&](double x, double) {
      // Striped: the materials alternate every column of cells, so that a block
      // holds short runs of each (the kernel gathers each point's parameters);
      // halves: long runs (each run's parameters as constants).
      const bool right = striped ? int(x / h) % 2 == 1 : x > 12 * h;
      return two_materials && right ? std::string("right") : std::string("body");
    });
    model::ModelSpec spec;
    spec.thickness           = thickness;
    spec.regions             = {test::region("body", model::RegionType::breakable, E, 0.2, rho)};
    const double k           = 100 * E / h;
    const auto       law = [&](double k_t, double k_s, double t_c, double c_c, double phi,
                         double G_f, const char *open_shear = "k_t") {
      return test::cfm_law(k_t, k_s, t_c, c_c, phi, G_f,
                           {{"Mixed mode", potential ? "potential" : "thesis"},
                            {"Open shear stiffness", open_shear}});
    };
    spec.interface_materials = {{"body", "body", law(k, k / 4, 5e6, 5e6, 30, 50)}};
    if (rate_law)
      {
        // The test's opening speeds (~1 m/s) against r_t = r_delta = 20 m/s:
        // strength and ultimate opening raised by 1.3-1.6 (so that points still fail in tension
        // within the 150 steps), some capped at 5.
        std::map<std::string, std::string> entries = {
          {"Opening rate reference r_delta [m/s]", "20"}, {"Opening rate exponent eta", "1.5"},
          {"Rate multiplier cap", "5"}, {"Opening rate relaxation time [s]", "3e-7"}};
        if (std::string(rate_law) == "RD-F")
          entries.insert({{"Strength rate reference r_t [m/s]", "20"},
                          {"Strength rate exponent xi", xi}});
        auto p = spec.interface_materials[0].law->properties();
        spec.interface_materials[0].law = laws::make_law(rate_law, p, entries);
      }
    if (two_materials)
      {
        spec.regions.push_back(test::region("right", model::RegionType::breakable, 2 * E, 0.25, rho));
        // weighted delta_eff on the common path
        const auto orthotropic = law(2 * k, k, 8e6, 6e6, 35, 80, potential ? "k_t" : "k_s");
        spec.interface_materials.push_back({"right", "right", orthotropic});
        spec.interface_materials.push_back({"body", "right", test::cfm_law(k, k / 2, 4e6, 4e6, 25, 40)});
      }
    const auto model         = model::build_model(mesh, spec);

    // An initial velocity of +-5 m/s (sigma ~ rho c v = 25 MPa >> t_c = 5 MPa) that
    // opens, closes and shears the interfaces: every branch of the law is visited
    // (checked below). The left side is held: supported cells take the general
    // code in both runs, next to plain ones.
    auto settings = [&] {
      dynamics::SolverSettings s;
      s.end_time = 1;
      s.initial_velocity[0].emplace("5 * sin(26 * x) * cos(13 * y)");
      s.initial_velocity[1].emplace("-5 * cos(20 * x + 3 * y)");
      s.boundary_conditions.push_back(test::condition("left", dynamics::BoundaryKind::fixed));
      if (body_force_and_damping)
        {
          s.body_force    = {3e3, -1e4};
          s.local_damping = 0.05;
        }
      return s;
    };
    dynamics::ExplicitSolver kernels(model, settings()), general(model, settings());
    // 150 steps: by then every branch has been visited (about 650 points damaged,
    // 85 broken in tension, 200 in shear, 190 in friction), and the round-off
    // differences have grown to ~1e-12. Fracture is chaotic -- a point that breaks
    // one step earlier in one run changes its neighbourhood at O(1) -- so the
    // two runs part after ~250 steps (1e-5 at 300), which is physics, not a bug.
    constexpr int steps = 150;
    for (int n = 0; n < steps; ++n)
      {
        kernels.step(false);
        general.step(true);
      }
    const auto  &u1 = kernels.displacement(), &u2 = general.displacement();
    const auto  &v1 = kernels.velocity(), &v2 = general.velocity();
    double       du = 0, dv = 0, u_max = 0, v_max = 0;
    for (std::size_t i = 0; i < u1.size(); ++i)
      {
        du    = std::max(du, std::abs(u1[i] - u2[i]));
        dv    = std::max(dv, std::abs(v1[i] - v2[i]));
        u_max = std::max(u_max, std::abs(u2[i]));
        v_max = std::max(v_max, std::abs(v2[i]));
      }
    // Each history field against its own scale (the largest magnitude in the
    // general run): tractions are ~1e6 Pa, openings ~1e-6 m.
    double scale[laws::max_history_fields] = {}, dissipated_scale = 0;
    for (std::size_t p = 0; p < model.n_interface_points; ++p)
      {
        const auto b = general.history(p);
        for (unsigned k = 0; k < laws::max_history_fields; ++k)
          scale[k] = std::max(scale[k], std::abs(b.field[k]));
        dissipated_scale = std::max(dissipated_scale, b.dissipated);
      }
    unsigned history_differs = 0;
    for (std::size_t p = 0; p < model.n_interface_points; ++p)
      {
        const auto a = kernels.history(p), b = general.history(p);
        bool differs = a.broken != b.broken ||
                       std::abs(a.dissipated - b.dissipated) > tolerance * dissipated_scale;
        for (unsigned k = 0; k < laws::max_history_fields; ++k)
          differs = differs || std::abs(a.field[k] - b.field[k]) > tolerance * scale[k];
        history_differs += differs;

      }
    const auto b = count_branches(model, general);
    test::report("kernels vs general code, %d steps%s%s%s: max |du|/max|u| = %.2e, max |dv|/max|v| = "
                 "%.2e, points whose history differs: %u; general run: %u damaged, %u broken in "
                 "tension, %u in shear, %u in friction of %zu",
                 steps, body_force_and_damping ? " (body force, damping 0.05)" : "",
                 two_materials ? (striped ? " (two materials in stripes, three laws)" : " (two materials, three laws)") : "",
                 potential ? " (mixed-mode potential)" : rate_law ? (std::string(" (") + rate_law + ", xi " + xi + ")").c_str() : "", du / u_max,
                 dv / v_max, history_differs, b.damaged, b.broken_tension, b.broken_shear, b.friction,
                 model.n_interface_points);
    // Every branch visited, or the comparison would prove nothing about it.
    EXPECT_GT(b.damaged, 0u);
    EXPECT_GT(b.broken_tension, 0u);
    EXPECT_GT(b.broken_shear, 0u);
    EXPECT_GT(b.friction, 0u);
    // The two run the same expressions (one point function, law_kernel.h) and
    // differ only by the compiler's fused multiply-adds and vector reassociation,
    // amplified by the fracture to ~1e-13 here. 1e-9 keeps a margin of ~1e4 and still
    // separates round-off from any wrong branch or missing term (O(1) differences).
    // (RD-F with xi < 1: see its test.)
    EXPECT_LT(du / u_max, tolerance);
    EXPECT_LT(dv / v_max, tolerance);
    EXPECT_EQ(history_differs, 0u);
  }
} // namespace

TEST(Kernels, EqualTheGeneralCode) { compare(false); }
TEST(Kernels, EqualTheGeneralCodeWithBodyForceAndDamping) { compare(true); }
TEST(Kernels, EqualTheGeneralCodeWithTwoMaterials) { compare(false, true); }
TEST(Kernels, EqualTheGeneralCodeWithTwoMaterialsInStripes)
{
  compare(false, true, false, nullptr, "1", 1e-9, true);
}
TEST(Kernels, EqualTheGeneralCodeWithThePotential) { compare(true, false, true); }
TEST(Kernels, EqualTheGeneralCodeWithThePotentialAndTheThesisLaw) { compare(false, true, true); }
TEST(Kernels, EqualTheGeneralCodeWithRdP) { compare(false, false, false, "RD-P"); }
TEST(Kernels, EqualTheGeneralCodeWithRdF) { compare(true, false, false, "RD-F"); }
// R6's xi = 0.2: the bracket (rate/r_t)^xi has an unbounded slope at rest, so the
// round-off by which the two runs' fused multiply-adds differ in a resting point's
// rate (a difference quotient: ulp(delta)/dt ~ 1e-8 m/s here) moves its strength by
// far more than an ulp: measured 2.6e-9 in v after 150 steps, against 6e-14 with
// xi = 1 above (the same code). 1e-7 keeps a margin of 40 and still catches a
// wrong branch or term (O(1)).
TEST(Kernels, EqualTheGeneralCodeWithRdFAtItsR6Exponent)
{
  compare(true, false, false, "RD-F", "0.2", 1e-7);
}
