// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// Contact stress test (issue 3): a cracked plate -- every interface broken, so each
// of its 32 triangles is a fragment held to its neighbours only by the broken law's
// compressive penalty and residual friction -- falls 10 mm onto an elastic base
// under gravity and collapses into a pile. Over 2e5 steps: the energy balance
// closes within 1 %, nothing is NaN, no fragment ends up inside another or inside
// the base, and the faces that slide or open apart are handed to general contact.
#include "../support/run_helpers.h"
#include "../support/test_meshes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

using namespace cfm;

namespace
{
  /// Depth of point (px, py) inside triangle c (0 if outside), in the current
  /// configuration: the smallest distance to its three edges.
  double depth_inside(const model::Model &m, const std::vector<double> &u, const std::size_t c,
                      const double px, const double py)
  {
    double depth = INFINITY;
    for (int j = 0; j < 3; ++j)
      {
        const unsigned a = m.cell_nodes[3 * c + j], b = m.cell_nodes[3 * c + (j + 1) % 3];
        const double   ax = m.reference_position[2 * a] + u[2 * a], ay = m.reference_position[2 * a + 1] + u[2 * a + 1];
        const double   bx = m.reference_position[2 * b] + u[2 * b], by = m.reference_position[2 * b + 1] + u[2 * b + 1];
        const double   len = std::hypot(bx - ax, by - ay);
        // Counter-clockwise cell: inside is to the left of a -> b.
        const double d = ((bx - ax) * (py - ay) - (by - ay) * (px - ax)) / len;
        depth          = std::min(depth, d);
      }
    return std::max(depth, 0.0);
  }
} // namespace

TEST(Pile, CrackedPlateFallsAndPilesUpWithoutPassingThrough)
{
  constexpr double E = 1e8, rho = 2500, h = 0.01;
  // Base 0.2 x 0.02 m (elastic, fixed at its bottom); plate 0.08 x 0.02 m of 8 x 2
  // squares (breakable), 10 mm above it.
  auto       mesh  = test::rectangle(20, 2, 0.2, 0.02, true);
  const auto plate = test::rectangle(8, 2, 0.08, 0.02, true, [](double, double) { return "plate"; });
  const auto off   = unsigned(mesh.vertices.size());
  for (auto v : plate.vertices)
    mesh.vertices.push_back({v[0] + 0.06, v[1] + 0.03});
  for (auto t : plate.triangles)
    mesh.triangles.push_back({t[0] + off, t[1] + off, t[2] + off});
  mesh.surface_tags["plate"] = 2;
  mesh.cell_region.resize(mesh.triangles.size(), 2);
  model::ModelSpec spec;
  spec.thickness = 0.01;
  spec.regions   = {test::region("body", model::RegionType::elastic, E, 0.2, rho),
                    test::region("plate", model::RegionType::breakable, E, 0.2, rho)};
  // k_t h / E = 100 (the thesis's order), friction 30 deg on the broken faces.
  spec.interface_materials = {{"plate", "plate", test::cfm_law(100 * E / h, 50 * E / h, 1e5, 2e5, 30, 10)}};
  auto model = model::build_model(mesh, spec);
  ASSERT_EQ(model.n_interface_points, 76u); // 38 interior edges of 32 triangles
  model.initially_broken.assign(model.n_interface_points, 1); // cracked: every interface starts broken

  dynamics::SolverSettings s;
  s.body_force             = {0, -9.81};
  s.contact                = true;
  s.contact_friction_angle = 30 * M_PI / 180;
  s.contact_damping        = 0.2; // lets the pile settle; booked as dissipated
  // A node enters contact between two steps at a finite depth g <= v dt and its
  // spring energy k g^2/2 appears without work: the balance error of a landing goes
  // as (omega_contact dt)^2 -- 1.2 % at 0.9 x the stable step, a quarter at 0.45 x.
  s.safety_factor          = 0.45;
  s.boundary_conditions.push_back(test::condition("bottom", dynamics::BoundaryKind::fixed));
  dynamics::ExplicitSolver solver(model, std::move(s));
  constexpr std::size_t steps = 200000;
  const auto           &u     = solver.displacement();
  double                max_error = 0, lowest = INFINITY;
  for (std::size_t n = 0; n < steps; ++n)
    {
      const bool measure = n % 500 == 0;
      solver.step(measure);
      if (measure && solver.time() > 0.01) // once the energies are more than round-off
        max_error = std::max(max_error, solver.measurements().energy_error);
      if (measure)
        {
          ASSERT_TRUE(std::isfinite(solver.measurements().kinetic)) << "step " << n;
        }
    }
  // No fragment node inside another cell (of the plate or of the base) by more than
  // 5 % of an edge, and every fragment above the base's top where it is now (the
  // soft base, E = 0.1 GPa, is indented under the corners that land on it: a
  // fragment node may sit below the base's undeformed top without being in it).
  std::vector<std::array<double, 2>> base_top; // current positions, by x
  for (std::size_t n = 0; n < model.n_nodes; ++n)
    if (std::abs(model.reference_position[2 * n + 1] - 0.02) < 1e-12) // the base's top
      base_top.push_back({model.reference_position[2 * n] + u[2 * n],
                          model.reference_position[2 * n + 1] + u[2 * n + 1]});
  std::sort(base_top.begin(), base_top.end());
  auto top_at = [&](const double x) {
    for (std::size_t i = 0; i + 1 < base_top.size(); ++i)
      if (x >= base_top[i][0] && x <= base_top[i + 1][0])
        {
          const double w = (x - base_top[i][0]) / (base_top[i + 1][0] - base_top[i][0] + 1e-300);
          return (1 - w) * base_top[i][1] + w * base_top[i + 1][1];
        }
    return 0.0; // beside the base: its bottom, the fixed support, is the floor
  };
  double deepest = 0;
  for (std::size_t n = 0; n < model.n_nodes; ++n)
    {
      const double px = model.reference_position[2 * n] + u[2 * n];
      const double py = model.reference_position[2 * n + 1] + u[2 * n + 1];
      ASSERT_TRUE(std::isfinite(px) && std::isfinite(py));
      if (model.reference_position[2 * n + 1] > 0.025)
        lowest = std::min(lowest, py - top_at(px));
      for (std::size_t c = 0; c < model.n_cells; ++c)
        {
          const unsigned *cn = &model.cell_nodes[3 * c];
          if (model.node_vertex[cn[0]] == model.node_vertex[n] || model.node_vertex[cn[1]] == model.node_vertex[n] ||
              model.node_vertex[cn[2]] == model.node_vertex[n])
            continue;
          const double dd = depth_inside(model, u, c, px, py);
          deepest = std::max(deepest, dd);
        }
    }

  const auto *cs = solver.contact_statistics();
  test::report("cracked plate (32 fragments) falling 10 mm onto a base, %zu steps (%.3f s): energy "
               "error <= %.2e, deepest node inside another cell %.2e of an edge, lowest fragment "
               "node %.2e m above the base's current top, penetration <= %.2e of an edge, %zu interface edges "
               "released to contact, %zu searches, friction + damping work %.3e J, contact %.2f s",
               steps, solver.time(), max_error, deepest / h, lowest,
               cs->max_penetration_per_edge, cs->released_edges, cs->searches, cs->friction_work,
               cs->seconds);
  EXPECT_LT(max_error, 0.01);        // the 1 %
  EXPECT_LT(deepest, 0.05 * h);      // no pass-through
  EXPECT_GT(lowest, -0.05 * h);
  EXPECT_GT(cs->released_edges, 0u); // the pile did break pairs apart
}

TEST(Pile, OneIntactBodyRunsNoContactSearch)
{
  // Contact on, one body, nothing broken, no tool: its outer edges cannot meet, so
  // contact must cost nothing -- no search at all (issue 3, "Cost").
  model::ModelSpec spec;
  spec.thickness   = 0.01;
  spec.regions     = {test::region("body", model::RegionType::elastic, 1e9, 0.2, 2500)};
  const auto model = model::build_model(test::rectangle(20, 4, 0.1, 0.02, true), spec);
  dynamics::SolverSettings s;
  s.body_force = {0, -9.81};
  s.contact    = true;
  s.boundary_conditions.push_back(test::condition("bottom", dynamics::BoundaryKind::fixed));
  dynamics::ExplicitSolver solver(model, std::move(s));
  for (int n = 0; n < 2000; ++n)
    solver.step(n % 100 == 0);
  const auto *cs = solver.contact_statistics();
  test::report("one intact body with contact on, 2000 steps: %zu searches, %zu candidate pairs",
               cs->searches, cs->candidates);
  EXPECT_EQ(cs->searches, 0u);
  EXPECT_EQ(cs->candidates, 0u);
}
