// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// What the energy watchdog names when a run creates energy (dynamics/energy_locator.h):
// a breakable plate set moving only in a small blob around (0.7, 0.3) must be located
// there, with (almost) all of its kinetic energy within five edges of the fastest node,
// the blob's own kinetic energy as the total, and the node's interface points named.
#include <cfm/dynamics/energy_locator.h>

#include "../support/run_helpers.h"
#include "../support/test_meshes.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace cfm;

TEST(EnergyLocator, FindsTheBlobThatMoves)
{
  const auto       mesh = test::rectangle(20, 10, 1.0, 0.5, false); // edges 0.05 m
  model::ModelSpec spec;
  spec.regions             = {test::region("body", model::RegionType::breakable, 1e9, 0.2, 1000)};
  spec.interface_materials = {{"body", "body", test::springs(1e12, 1e12)}};
  const auto model         = model::build_model(mesh, spec);

  dynamics::SolverSettings s;
  s.end_time = 1e-6;
  // 1 m/s in x, falling off over 0.03 m around (0.7, 0.3): 0.6 edge.
  const std::string blob = "exp(-((x - 0.7)^2 + (y - 0.3)^2) / 0.0009)";
  s.initial_velocity[0].emplace(blob);
  dynamics::ExplicitSolver solver(model, std::move(s));

  double expected_total = 0, fastest = 0;
  for (std::size_t n = 0; n < model.n_nodes; ++n)
    {
      const double x = model.reference_position[2 * n], y = model.reference_position[2 * n + 1];
      const double v = std::exp(-((x - 0.7) * (x - 0.7) + (y - 0.3) * (y - 0.3)) / 0.0009);
      expected_total += 0.5 * model.mass[n] * v * v;
      fastest = std::max(fastest, v);
    }
  const auto h = dynamics::locate_kinetic_energy(model, solver, 5 * 0.05);
  // The mesh has a vertex at (0.7, 0.3): its nodes move at 1 m/s, the fastest.
  EXPECT_NEAR(h.x, 0.7, 1e-12);
  EXPECT_NEAR(h.y, 0.3, 1e-12);
  EXPECT_NEAR(h.speed, fastest, 1e-12);
  EXPECT_NEAR(h.total, expected_total, 1e-12 * expected_total);
  // exp(-r^2/0.0009) at r = 0.25 is 1e-30: everything is within five edges.
  EXPECT_GT(h.share, 1 - 1e-12);
  EXPECT_GT(h.points, 0u);
  EXPECT_EQ(h.failed, 0u);
  EXPECT_NE(h.interfaces.find("body-body"), std::string::npos) << h.interfaces;
  EXPECT_NE(h.describe().find("(0.7, 0.3) m"), std::string::npos) << h.describe();
}
