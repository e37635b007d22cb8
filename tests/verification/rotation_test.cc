// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// Finite rotations (issue 3): a breakable fragment carried through a prescribed
// rigid rotation of 90 degrees and back carries no stress with co-rotational
// kinematics; small-strain kinematics, shown beside it, does not.
#include "../support/run_helpers.h"
#include "../support/test_meshes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

using namespace cfm;

namespace
{
  constexpr double E = 10e9, h = 0.01;

  /// Largest |stress| (any component, any cell) over the rotation, and the angle
  /// reached [rad].
  std::pair<double, double> rotate(const dynamics::Kinematics kinematics)
  {
    auto mesh = test::rectangle(8, 4, 8 * h, 4 * h, true);
    // Every edge on a curve "all", so that every node is prescribed.
    mesh.curve_tags["all"] = 105;
    std::set<std::pair<unsigned, unsigned>> edges;
    for (const auto &t : mesh.triangles)
      for (int k = 0; k < 3; ++k)
        edges.insert(std::minmax(t[k], t[(k + 1) % 3]));
    for (const auto &[a, b] : edges)
      mesh.boundary_edges.push_back({{a, b}, 105});

    model::ModelSpec spec;
    spec.thickness           = 0.01;
    spec.regions             = {test::region("body", model::RegionType::breakable, E, 0.25, 2500)};
    spec.interface_materials = {{"body", "body", test::cfm_law(100 * E / h, 40 * E / h, 5e6, 5e6, 30, 50)}};
    const auto model         = model::build_model(mesh, spec);

    dynamics::SolverSettings s;
    s.kinematics = kinematics;
    s.end_time   = 1e-3;
    s.time_step  = 5e-7; // 2000 steps; every dof is prescribed, no stability limit applies
    s.force_time_step = true;
    // theta(t) = pi/2 sin(pi t / T): 0 -> 90 degrees at T/2 -> 0, about the centre.
    const std::string theta = "(1.5707963267948966 * sin(3.141592653589793 * t / 1e-3))";
    s.boundary_conditions.push_back(test::condition(
      "all", dynamics::BoundaryKind::displacement,
      "0.04 + (x - 0.04) * cos" + theta + " - (y - 0.02) * sin" + theta + " - x",
      "0.02 + (x - 0.04) * sin" + theta + " + (y - 0.02) * cos" + theta + " - y"));
    dynamics::ExplicitSolver solver(model, std::move(s));
    double worst = 0, angle = 0;
    std::vector<double> strain, stress;
    const auto steps = std::size_t(1e-3 / 5e-7 + 0.5);
    for (std::size_t n = 0; n < steps; ++n)
      {
        solver.step(false);
        if (n % 50 == 0 || n + 1 == steps)
          {
            solver.cell_fields(strain, stress);
            for (const double x : stress)
              worst = std::max(worst, std::abs(x));
            angle = std::max(angle, 1.5707963267948966 * std::sin(3.141592653589793 * solver.time() / 1e-3));
          }
      }
    return {worst, angle};
  }
} // namespace

TEST(FiniteRotation, RigidRotationOf90DegreesAndBackCarriesNoStress)
{
  const auto [corotational, angle] = rotate(dynamics::Kinematics::corotational);
  const auto [small_strain, angle2] = rotate(dynamics::Kinematics::small_strain);
  test::report("rigid rotation to %.1f deg and back: max |stress|/E = %.2e (co-rotational), "
               "%.2e (small strain)", angle * 180 / M_PI, corotational / E, small_strain / E);
  EXPECT_GT(angle, 0.999 * M_PI / 2); // the 90 degrees were reached
  // The bound: round-off of the polar decomposition (~1e-16 relative on
  // strains of a unit-sized F) times E, far below 1e-8 E.
  EXPECT_LT(corotational / E, 1e-8);
  // Small strain measures (cos 90 - 1) = -1 as strain at 90 degrees: stress ~ E.
  EXPECT_GT(small_strain / E, 0.1);
  (void)angle2;
}
