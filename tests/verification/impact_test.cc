// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// Contact (issue 3): two identical elastic blocks colliding head-on against the 1-D
// elastic impact solution (nu = 0, so that plane stress is exactly 1-D): contact
// lasts 2 L / c, c = sqrt(E / rho), and the blocks leave with their velocities
// exchanged (each rebounds at -v); momentum is conserved throughout.
#include "../support/run_helpers.h"
#include "../support/test_meshes.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace cfm;

TEST(Impact, TwoBlocksHeadOnMatchTheOneDimensionalSolution)
{
  constexpr double E = 10e9, rho = 2500, L = 0.1, W = 0.02, gap = 0.001, v0 = 1;
  constexpr unsigned nx = 40, ny = 8;
  // Two 40 x 8 blocks, the right one shifted by L + gap (no shared vertices).
  auto       mesh = test::rectangle(nx, ny, L, W, true);
  const auto b    = test::rectangle(nx, ny, L, W, true);
  const auto offset = unsigned(mesh.vertices.size());
  for (auto v : b.vertices)
    mesh.vertices.push_back({v[0] + L + gap, v[1]});
  for (auto t : b.triangles)
    mesh.triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
  for (auto r : b.cell_region)
    mesh.cell_region.push_back(r);

  model::ModelSpec spec;
  spec.thickness   = 0.01;
  spec.regions     = {test::region("body", model::RegionType::elastic, E, 0.0, rho)};
  const auto model = model::build_model(mesh, spec);

  dynamics::SolverSettings s;
  const double c     = std::sqrt(E / rho);
  const double t_hit = gap / (2 * v0);
  s.end_time         = t_hit + 3 * L / c;
  s.initial_velocity[0].emplace("x < 0.1005 ? 1 : -1");
  s.contact = true;
  dynamics::ExplicitSolver solver(model, std::move(s));

  double first_contact = -1, last_contact = -1, max_momentum = 0, max_energy_error = 0;
  double       first_half = -1, last_half = -1;
  const double plateau = rho * c * v0 * W * spec.thickness; // [N]
  const auto steps = std::size_t(solver.measurements().time + (t_hit + 3 * L / c) / solver.time_step());
  const auto &vel  = solver.velocity();
  for (std::size_t n = 0; n < steps; ++n)
    {
      solver.step(n % 10 == 0);
      if (n % 10 == 0)
        max_energy_error = std::max(max_energy_error, solver.measurements().energy_error);
      const auto *cs = solver.contact_statistics();
      if (cs->active > 0)
        {
          if (first_contact < 0)
            first_contact = solver.time();
          last_contact = solver.time();
        }
      // The 1-D contact force is a rectangular pulse of height rho c v0 A: its
      // duration is measured at half that height (the discrete pulse's edges are
      // smeared over a few cells by dispersion and by nodes that touch first or
      // leave last).
      if (cs->normal_sum > 0.5 * plateau)
        {
          if (first_half < 0)
            first_half = solver.time();
          last_half = solver.time();
        }
      double p = 0, scale = 0;
      for (std::size_t k = 0; k < model.n_nodes; ++k)
        {
          p += model.mass[k] * vel[2 * k];
          scale += model.mass[k] * std::abs(vel[2 * k]);
        }
      max_momentum = std::max(max_momentum, std::abs(p) / scale);
    }
  // Mean velocity of each block after separation.
  double va = 0, vb = 0, ma = 0, mb = 0;
  for (std::size_t k = 0; k < model.n_nodes; ++k)
    if (model.reference_position[2 * k] < L + 0.5 * gap)
      va += model.mass[k] * vel[2 * k], ma += model.mass[k];
    else
      vb += model.mass[k] * vel[2 * k], mb += model.mass[k];
  va /= ma, vb /= mb;
  const double duration = last_half - first_half, expected = 2 * L / c;
  const double touching = last_contact - first_contact;
  const auto  *cs       = solver.contact_statistics();
  test::report("head-on impact, 2 x %u cells, v = +-%.0f m/s: contact force above half the 1-D "
               "plateau for %.4g us (1-D: %.4g us, %+.2f %%; any node touching: %.4g us), rebound %.4f / %.4f m/s (1-D: -1 / +1), momentum %.1e of sum m|v|, "
               "max penetration %.2e of an edge (%.2e m), %zu searches, energy error %.1e",
               unsigned(model.n_cells / 2), v0, duration * 1e6, expected * 1e6,
               100 * (duration / expected - 1), touching * 1e6, va, vb, max_momentum, cs->max_penetration_per_edge,
               cs->max_penetration, cs->searches, max_energy_error);
  EXPECT_NEAR(duration / expected, 1, 0.02); // the 2 %
  EXPECT_NEAR(va, -v0, 0.02 * v0);
  EXPECT_NEAR(vb, v0, 0.02 * v0);
  EXPECT_LT(max_momentum, 1e-12);                 // round-off: forces are pairwise
  EXPECT_LT(cs->max_penetration_per_edge, 0.01);  // the 1 % of an edge
  // Not a goal of this test, a sanity bound: a node that enters contact between two
  // steps starts at a finite gap g <= v_rel dt, and its spring energy k g^2 / 2
  // appears without work -- 18 nodes x 1e8 N/m x (8e-7 m)^2 / 2 = 6e-4 J of 0.05 J,
  // the 1.3 % measured. It falls with dt^2.
  EXPECT_LT(max_energy_error, 0.03);
}
