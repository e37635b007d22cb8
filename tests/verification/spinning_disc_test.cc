// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// Finite rotations (issue 3): a breakable disc spinning freely for 10 revolutions
// against the plane-stress rotating-disc solution (Timoshenko & Goodier):
//   sigma_r = (3+nu)/8 rho w^2 (R^2 - r^2),
//   sigma_t = rho w^2/8 ((3+nu) R^2 - (1+3nu) r^2),
// centre sigma_r = sigma_t = (3+nu) rho w^2 R^2 / 8.
#include "../support/run_helpers.h"
#include "../support/test_meshes.h"

#include <cfm/mesh/mesh.h>

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

using namespace cfm;

TEST(SpinningDisc, StressesMatchTheRotatingDiscSolutionWithoutDrift)
{
  constexpr double E = 10e9, nu = 0.25, rho = 2500, R = 0.05, w = 2000; // 25 MPa = rho w^2 R^2
  const std::string geo   = std::string(CFM_TEST_DATA) + "/disc.geo";
  const std::string cache = (std::filesystem::temp_directory_path() / "cfm-test-meshes").string();
  const auto        mesh  = mesh::read_gmsh(mesh::mesh_geo_file(geo, cache), 1.0);
  const auto        stats = mesh::statistics(mesh);

  model::ModelSpec spec;
  spec.thickness = 0.01;
  spec.regions   = {test::region("disc", model::RegionType::breakable, E, nu, rho)};
  // Elastic interfaces with k_s != k_t, so that a frame that did not turn with the
  // disc would mix them up; k_t h/E = 100 keeps their effect on stress ~2e-3
  // (patch test).
  const double k = 100 * E / stats.edge_mean;
  spec.interface_materials = {{"disc", "disc", test::springs(k, k / 2)}};
  const auto model = model::build_model(mesh, spec);

  dynamics::SolverSettings s;
  const double revolution = 2 * M_PI / w;
  s.end_time = 10 * revolution;
  // Rigid rotation about the centre from an unstressed state: the disc expands
  // into the spinning equilibrium and breathes about it (undamped), so stresses
  // are compared as averages over four revolutions (~120 breathing periods).
  s.initial_velocity[0].emplace("-2000 * y");
  s.initial_velocity[1].emplace("2000 * x");
  dynamics::ExplicitSolver solver(model, std::move(s));
  const auto steps      = std::size_t(10 * revolution / solver.time_step());
  const auto per_sample = std::max<std::size_t>(1, steps / 2000);

  // Per cell: mean stress (sigma_r + sigma_t)/2 = (sxx + syy)/2, and the invariant
  // deviator sqrt(((sxx - syy)/2)^2 + sxy^2) = |sigma_r - sigma_t|/2, averaged over
  // revolutions 2-5 and over revolutions 7-10 (the first holds the start from
  // rest), on cells with r < 0.8 R (away from the rim,
  // where one cell cannot resolve sigma_r -> 0).
  std::vector<double> strain, stress, mean_first(model.n_cells, 0), mean_last(model.n_cells, 0),
    dev_last(model.n_cells, 0);
  double samples_first = 0, samples_last = 0, max_energy_error = 0;
  for (std::size_t n = 0; n < steps; ++n)
    {
      const bool sample = n % per_sample == 0;
      solver.step(sample);
      if (!sample)
        continue;
      max_energy_error = std::max(max_energy_error, solver.measurements().energy_error);
      const double t   = solver.time();
      const bool   first = t > revolution && t < 5 * revolution, last = t > 6 * revolution;
      if (!first && !last)
        continue;
      solver.cell_fields(strain, stress);
      for (std::size_t c = 0; c < model.n_cells; ++c)
        {
          const double m = 0.5 * (stress[3 * c] + stress[3 * c + 1]);
          const double d = std::hypot(0.5 * (stress[3 * c] - stress[3 * c + 1]), stress[3 * c + 2]);
          (first ? mean_first : mean_last)[c] += m;
          if (last)
            dev_last[c] += d;
        }
      (first ? samples_first : samples_last) += 1;
    }
  const double centre = (3 + nu) * rho * w * w * R * R / 8;
  double       err_mean = 0, err_dev = 0, drift = 0, norm = 0;
  for (std::size_t c = 0; c < model.n_cells; ++c)
    {
      double x = 0, y = 0;
      for (int j = 0; j < 3; ++j)
        {
          // Cell centroid in the reference configuration (the disc turns; r does not).
          x += model.reference_position[2 * model.cell_nodes[3 * c + j]] / 3;
          y += model.reference_position[2 * model.cell_nodes[3 * c + j] + 1] / 3;
        }
      const double r2 = x * x + y * y;
      if (r2 > 0.64 * R * R)
        continue;
      const double sr = (3 + nu) / 8 * rho * w * w * (R * R - r2);
      const double st = rho * w * w / 8 * ((3 + nu) * R * R - (1 + 3 * nu) * r2);
      const double m1 = mean_first[c] / samples_first, m10 = mean_last[c] / samples_last;
      err_mean += std::pow(m10 - 0.5 * (sr + st), 2);
      err_dev += std::pow(dev_last[c] / samples_last - 0.5 * std::abs(sr - st), 2);
      drift += std::pow(m10 - m1, 2);
      norm += 1;
    }
  err_mean = std::sqrt(err_mean / norm) / centre;
  err_dev  = std::sqrt(err_dev / norm) / centre;
  drift    = std::sqrt(drift / norm) / centre;
  test::report("spinning disc, %zu cells, %zu steps, 10 revolutions at %.0f rad/s: centre "
               "stress %.3g MPa; RMS error of (sr+st)/2 %.2e, of |sr-st|/2 %.2e (of the centre "
               "value); revolutions 7-10 vs 2-5: %.2e; max energy error %.2e",
               model.n_cells, steps, w, centre / 1e6, err_mean, err_dev, drift, max_energy_error);
  // 2 % (the tolerance): CST discretisation at h = R/8 and the interface
  // compliance (~E/(k_t h) = 5e-3) are each below 1 %.
  EXPECT_LT(err_mean, 0.02);
  EXPECT_LT(err_dev, 0.02);
  // No drift: revolutions 7-10 = revolutions 2-5 to 0.5 % (the undamped breathing
  // about the equilibrium, of the order of the stress itself, leaves ~1/(pi x 120
  // periods) of its amplitude in a four-revolution mean).
  EXPECT_LT(drift, 0.005);
  EXPECT_LT(max_energy_error, 1e-4);
}
