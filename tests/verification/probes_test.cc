// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// Probes (io/probes.h) on the d'Alembert wave of wave_test.cc: a strip with nu = 0
// carries u(x, t) = U(t - x/c) from its driven left end, so at a probe point the
// displacement is U(t - x/c), the velocity U'(t - x/c) and the stress
// -E U'(t - x/c)/c. Sampled at times that are not step times (interval 0.37 dt
// over the front), a probe must give these to the scheme's own error (the wave
// test's dispersion at this mesh), and at step times exactly the solver's state.
#include <cfm/io/probes.h>
#include <cfm/io/scene.h>

#include "../support/run_helpers.h"
#include "../support/strip_wave.h"
#include "../support/test_meshes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

using namespace cfm;

namespace
{
  using namespace test::strip_wave;

  std::vector<std::vector<double>> read_csv(const std::string &file)
  {
    std::ifstream                    in(file);
    std::string                      line;
    std::vector<std::vector<double>> rows;
    std::getline(in, line); // header
    while (std::getline(in, line))
      {
        std::vector<double> r;
        std::stringstream   s(line);
        std::string         item;
        while (std::getline(s, item, ','))
          r.push_back(std::stod(item));
        rows.push_back(r);
      }
    return rows;
  }

  struct Strip
  {
    model::Model                              model;
    std::unique_ptr<dynamics::ExplicitSolver> solver;
    Strip()
    {
      const auto       mesh = test::rectangle(160, 8, L, H);
      model::ModelSpec spec;
      spec.regions = {test::region("body", model::RegionType::elastic, E, 0.0, rho)};
      model        = model::build_model(mesh, spec);
      dynamics::SolverSettings s;
      s.end_time = 0.8 * L / c;
      s.boundary_conditions.push_back(test::condition(
        "left", dynamics::BoundaryKind::velocity,
        "0.1 * (t < " + std::to_string(tr) + " ? 0.5 * (1 - cos(pi * t / " + std::to_string(tr) +
          ")) : 1)"));
      solver = std::make_unique<dynamics::ExplicitSolver>(model, std::move(s));
    }
  };
} // namespace

TEST(Probes, SampleTheWaveAtExactTimesBetweenSteps)
{
  Strip        strip;
  const double dt = strip.solver->time_step();
  io::ProbeSpec point;
  point.name     = "gauge";
  point.points   = {{0.6 * L, 0.37 * H}}; // inside a cell, not on a node
  point.interval = 0.37 * dt;
  point.where    = "test";
  const auto dir = std::filesystem::temp_directory_path() / "cfm_probes_test";
  std::filesystem::create_directories(dir);
  io::ProbeRecorder probes(strip.model, {point}, true);
  probes.start(*strip.solver, dir.string());
  const double end = 0.6 * L / c + 1.5 * tr; // past the front at the gauge
  while (strip.solver->time() < end)
    {
      strip.solver->step(false);
      probes.after_step(*strip.solver);
    }
  const auto rows = read_csv((dir / "probe_gauge.csv").string());
  ASSERT_GT(rows.size(), 100u);
  double worst_u = 0, worst_v = 0, worst_s = 0, worst_time = 0;
  for (std::size_t k = 0; k < rows.size(); ++k)
    {
      const auto  &r   = rows[k];
      const double t   = r[0], tau = t - 0.6 * L / c;
      worst_time       = std::max(worst_time, std::abs(t - k * point.interval));
      worst_u          = std::max(worst_u, std::abs(r[4] - U(tau)));
      worst_v          = std::max(worst_v, std::abs(r[6] - V(tau)));
      worst_s          = std::max(worst_s, std::abs(r[8] + E * V(tau) / c));
    }
  const double u_scale = U(1.5 * tr), s_scale = E * v0 / c;
  test::report("gauge at x = 0.6 L, %zu samples every 0.37 dt: max error u %.2e of U, v %.2e of "
               "v0, sxx %.2e of E v0/c", rows.size(), worst_u / u_scale, worst_v / v0,
               worst_s / s_scale);
  EXPECT_LT(worst_time, 1e-12 * end); // at their exact times (15 digits written)
  // The scheme's dispersion on this mesh (h = L/160, the front 16 cells long):
  // wave_test.cc measures an L2 error of ~1e-2 of U at h = L/160; a pointwise
  // sample of the front's steepest part errs more in v and stress (the slope of
  // a dispersed front), so 3 % of U and 8 % of v0, E v0/c bound them. A probe
  // that sampled a step early or late would miss by v0 dt, the wrong cell by the
  // front's slope over a cell: far above.
  EXPECT_LT(worst_u / u_scale, 0.03);
  EXPECT_LT(worst_v / v0, 0.08);
  EXPECT_LT(worst_s / s_scale, 0.08);
}

TEST(Probes, AtStepTimesTheyAreTheSolversState)
{
  // Sampled every step, the displacement of a probe on a node is the node's u
  // at that step, to round-off (the interpolation in time adds nothing there).
  Strip         strip;
  const double  dt = strip.solver->time_step();
  io::ProbeSpec point;
  point.name     = "node";
  point.points   = {{0.5 * L, 0.0}}; // a mesh vertex on the bottom edge
  point.interval = dt;
  point.where    = "test";
  const auto dir = std::filesystem::temp_directory_path() / "cfm_probes_test";
  std::filesystem::create_directories(dir);
  io::ProbeRecorder probes(strip.model, {point}, true);
  probes.start(*strip.solver, dir.string());
  unsigned node = 0;
  for (unsigned n = 0; n < strip.model.n_nodes; ++n)
    if (std::hypot(strip.model.reference_position[2 * n] - 0.5 * L,
                   strip.model.reference_position[2 * n + 1]) < 1e-12)
      node = n;
  std::vector<double> expected{0.0};
  for (int k = 0; k < 2000; ++k)
    {
      strip.solver->step(false);
      probes.after_step(*strip.solver);
      expected.push_back(strip.solver->displacement()[2 * node]);
    }
  const auto rows = read_csv((dir / "probe_node.csv").string());
  ASSERT_GE(rows.size(), 2000u);
  double worst = 0, largest = 0;
  for (std::size_t k = 0; k < 2000; ++k)
    worst = std::max(worst, std::abs(rows[k][4] - expected[k])),
    largest = std::max(largest, std::abs(expected[k]));
  EXPECT_GT(largest, 0.0);
  EXPECT_LE(worst, 1e-12 * largest);
}

TEST(Probes, APointOutsideTheMeshIsRefusedWithItsProbe)
{
  Strip         strip;
  io::ProbeSpec point;
  point.name     = "far";
  point.points   = {{2 * L, 0.5 * H}};
  point.interval = 1e-6;
  point.where    = "'scene.prm', subsection 'Probe far'";
  try
    {
      io::ProbeRecorder probes(strip.model, {point}, true);
      FAIL() << "a point outside the mesh must be refused";
    }
  catch (const io::InputError &e)
    {
      EXPECT_NE(std::string(e.what()).find("Probe far"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("outside the mesh"), std::string::npos) << e.what();
    }
}
