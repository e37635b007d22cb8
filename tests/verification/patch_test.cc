// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// Verification (c): patch test on an unstructured breakable mesh. Uniform stress
// sigma_xx = sigma (traction on the right, rollers left and bottom). Interfaces of
// finite stiffness add a compliance E/(k_t h) to the continuum: the deviation of
// the cell stresses from uniform and of the apparent modulus from E must fall in
// proportion to E/(k_t h).
#include <cfm/dynamics/static_solver.h>
#include <cfm/mesh/mesh.h>
#include <cfm/model/fields.h>

#include "../support/run_helpers.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

using namespace cfm;

namespace
{
  struct PatchResult
  {
    double              alpha, stress_deviation, modulus_deviation, residual;
    std::vector<double> displacement;
    unsigned            iterations;
  };

  PatchResult patch(const mesh::Mesh &mesh, const double alpha,
                    const dynamics::StaticOptions &options = {})
  {
    constexpr double E = 20e9, nu = 0.25, sigma = 1e6;
    const auto       stats = mesh::statistics(mesh);
    model::ModelSpec spec;
    spec.regions = {test::region("body", model::RegionType::breakable, E, nu, 2500)};
    const double k_t = alpha * E / stats.edge_mean;
    // k_s/k_t = G/E as Eq 5-12.
    spec.interface_materials = {{"body", "body", test::springs(k_t, k_t / (2 * (1 + nu)))}};
    const auto model = model::build_model(mesh, spec);

    std::vector<double> load(2 * model.n_nodes, 0.0);
    dynamics::add_boundary_traction(model, "right", sigma, 0, load);
    std::vector<std::pair<unsigned, double>> constraints;
    for (const unsigned n : model.boundary("left").nodes)
      constraints.emplace_back(2 * n, 0.0);
    for (const unsigned n : model.boundary("bottom").nodes)
      constraints.emplace_back(2 * n + 1, 0.0);
    std::sort(constraints.begin(), constraints.end());
    constraints.erase(std::unique(constraints.begin(), constraints.end()), constraints.end());
    const auto solution = dynamics::solve_linear_static(model, load, constraints, options);

    std::vector<double> strain, stress;
    model::cell_strain_stress(model, solution.displacement, strain, stress);
    double deviation = 0;
    for (std::size_t c = 0; c < model.n_cells; ++c)
      deviation = std::max({deviation, std::abs(stress[3 * c] - sigma) / sigma,
                            std::abs(stress[3 * c + 1]) / sigma, std::abs(stress[3 * c + 2]) / sigma});
    const auto &right = model.boundary("right").nodes;
    double      u_right = 0;
    for (const unsigned n : right)
      u_right += solution.displacement[2 * n] / right.size();
    const double apparent_modulus = sigma / u_right; // L = 1 m
    return {alpha,     deviation, std::abs(apparent_modulus - E) / E, solution.residual,
            solution.displacement, solution.iterations};
  }
} // namespace

TEST(PatchTest, DeviationFromUniformFallsAsTheInterfacesStiffen)
{
  const std::string geo   = std::string(CFM_TEST_DATA) + "/patch_square.geo";
  const std::string cache = (std::filesystem::temp_directory_path() / "cfm-test-meshes").string();
  const auto mesh = mesh::read_gmsh(mesh::mesh_geo_file(geo, cache), 1.0);
  const auto stats = mesh::statistics(mesh);
  test::report("patch test: %zu cells, edge mean %.3g m, smallest angle %.1f deg", stats.cells,
               stats.edge_mean, stats.smallest_angle_deg);
  test::report("  %10s %18s %18s %12s", "k_t h/E", "stress deviation", "modulus deviation",
               "residual");
  std::vector<PatchResult> results;
  for (const double alpha : {1e2, 1e3, 1e4})
    {
      results.push_back(patch(mesh, alpha));
      const auto &r = results.back();
      test::report("  %10.0e %18.4e %18.4e %12.2e", r.alpha, r.stress_deviation,
                   r.modulus_deviation, r.residual);
      EXPECT_LT(r.residual, 1e-8); // the direct solve itself is exact to rounding
    }
  // Least-squares slope of log(deviation) against log(E/(k_t h)).
  auto slope = [&](auto get) {
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (const auto &r : results)
      {
        const double x = std::log(1 / r.alpha), y = std::log(get(r));
        sx += x, sy += y, sxx += x * x, sxy += x * y;
      }
    const double n = results.size();
    return (n * sxy - sx * sy) / (n * sxx - sx * sx);
  };
  const double s_stress  = slope([](const PatchResult &r) { return r.stress_deviation; });
  const double s_modulus = slope([](const PatchResult &r) { return r.modulus_deviation; });
  test::report("  fitted slopes: stress %.3f, modulus %.3f (1 = proportional to E/(k_t h))",
               s_stress, s_modulus);
  // Proportionality: slope 1 within 0.1 (first-order compliance perturbation).
  EXPECT_NEAR(s_stress, 1.0, 0.1);
  EXPECT_NEAR(s_modulus, 1.0, 0.1);
  // Issue's bound at k_t h/E = 1e4.
  EXPECT_LT(results.back().stress_deviation, 1e-3);
  EXPECT_LT(results.back().modulus_deviation, 1e-3);
}

TEST(PatchTest, FreeRigidMotionIsPinnedWhenTheLoadsBalance)
{
  // The patch pulled in x with only its left edge held in x: nothing stops a y
  // translation, so K is singular (R6's strip is held the same way in x). The
  // loads do no work on that motion, so the solution exists up to it: the solver
  // pins one dof (and says so) and the stresses are those of the patch with a pin
  // of the test's own choosing (another node's y) to round-off (1e-9 of sigma: two
  // direct solves of the same well-conditioned problem). A y traction on the right pushes the free body
  // along the free motion: no equilibrium, a clear error.
  const std::string geo   = std::string(CFM_TEST_DATA) + "/patch_square.geo";
  const std::string cache = (std::filesystem::temp_directory_path() / "cfm-test-meshes").string();
  const auto mesh = mesh::read_gmsh(mesh::mesh_geo_file(geo, cache), 1.0);
  constexpr double E = 20e9, nu = 0.25, sigma = 1e6;
  model::ModelSpec spec;
  spec.regions = {test::region("body", model::RegionType::breakable, E, nu, 2500)};
  const double k_t = 1e3 * E / mesh::statistics(mesh).edge_mean;
  spec.interface_materials = {{"body", "body", test::springs(k_t, k_t / (2 * (1 + nu)))}};
  const auto model = model::build_model(mesh, spec);

  std::vector<double> load(2 * model.n_nodes, 0.0);
  dynamics::add_boundary_traction(model, "right", sigma, 0, load);
  std::vector<std::pair<unsigned, double>> left_only, held;
  for (const unsigned n : model.boundary("left").nodes)
    left_only.emplace_back(2 * n, 0.0);
  held = left_only; // and one y dof of its own choosing: a reaction-free pin, too
  held.emplace_back(2 * model.boundary("left").nodes.front() + 1, 0.0);

  const auto pinned = dynamics::solve_linear_static(model, load, left_only);
  const auto full   = dynamics::solve_linear_static(model, load, held);
  test::report("free y translation: %s", pinned.note.c_str());
  EXPECT_NE(pinned.note.find("y translation"), std::string::npos) << pinned.note;
  EXPECT_TRUE(full.note.empty()) << full.note;
  EXPECT_LT(pinned.residual, 1e-8);
  std::vector<double> strain, s_pinned, s_full;
  model::cell_strain_stress(model, pinned.displacement, strain, s_pinned);
  model::cell_strain_stress(model, full.displacement, strain, s_full);
  double difference = 0;
  for (std::size_t k = 0; k < s_full.size(); ++k)
    difference = std::max(difference, std::abs(s_pinned[k] - s_full[k]) / sigma);
  test::report("  largest cell stress difference from the patch pinned elsewhere: %.2e sigma", difference);
  EXPECT_LT(difference, 1e-9);

  dynamics::add_boundary_traction(model, "right", 0, 0.1 * sigma, load);
  try
    {
      dynamics::solve_linear_static(model, load, left_only);
      ADD_FAILURE() << "a body pushed along a free motion must not solve";
    }
  catch (const std::runtime_error &e)
    {
      EXPECT_NE(std::string(e.what()).find("no static equilibrium"), std::string::npos) << e.what();
    }
}

TEST(PatchTest, EveryLooseFragmentIsPinnedOnItsOwn)
{
  // Every interface of the patch broken before the start: each cell is a body of
  // its own (its three DG nodes), the left edge's held in x, the others free in
  // every rigid mode, and no load. Pinned body by body the reduced stiffness is
  // regular: the solve must succeed (CHOLMOD refuses a singular one) with u = 0,
  // and the note names the first five bodies and counts the rest (a note per
  // fragment of a fragmented start would be pages long).
  const std::string geo   = std::string(CFM_TEST_DATA) + "/patch_square.geo";
  const std::string cache = (std::filesystem::temp_directory_path() / "cfm-test-meshes").string();
  const auto mesh = mesh::read_gmsh(mesh::mesh_geo_file(geo, cache), 1.0);
  model::ModelSpec spec;
  spec.regions = {test::region("body", model::RegionType::breakable, 20e9, 0.25, 2500)};
  spec.interface_materials = {{"body", "body", test::springs(1e13, 4e12)}};
  auto model = model::build_model(mesh, spec);
  model.initially_broken.assign(model.n_interface_points, 1);
  std::vector<double>                      load(2 * model.n_nodes, 0.0);
  std::vector<std::pair<unsigned, double>> left;
  for (const unsigned n : model.boundary("left").nodes)
    left.emplace_back(2 * n, 0.0);
  const auto s = dynamics::solve_linear_static(model, load, left);
  test::report("%zu loose cells: %.200s...", model.n_cells, s.note.c_str());
  EXPECT_NE(s.note.find("and " + std::to_string(model.n_cells - 5) + " more bodies"), std::string::npos) << s.note;
  double largest = 0;
  for (const double u : s.displacement)
    largest = std::max(largest, std::abs(u));
  EXPECT_EQ(largest, 0.0);
  // Each body's free modes pinned once: 3 per cell less what the left edge holds.
  // (A cell at the edge by a corner alone is not the edge's: its node is free.)
  std::vector<char> held(model.n_nodes, 0);
  for (const auto &[dof, value] : left)
    held[dof / 2] = 1;
  std::size_t held_modes = 0;
  for (std::size_t c = 0; c < model.n_cells; ++c)
    {
      int on_left = 0;
      for (int k = 0; k < 3; ++k)
        on_left += held[model.cell_nodes[3 * c + k]];
      held_modes += std::min(on_left, 2); // one node stops x; two also the rotation
    }
  EXPECT_EQ(s.free_dofs, 2 * model.n_nodes - left.size() - (3 * model.n_cells - held_modes));
}

TEST(PatchTest, TrilinosSolversAgreeWithCholmod)
{
  // The static solve's Trilinos paths (issue 11 item 6) on the patch test at
  // k_t h/E = 1e3: Amesos's KLU is a direct solve (equal to CHOLMOD to rounding:
  // 1e-9 of the largest displacement allows cond(K) ~ 1e7 times 1e-16); CG with
  // ML to a relative residual of 1e-10 (AztecOO's CG loses precision before
  // 1e-12 here) leaves an error of at most cond(K) x 1e-10: bound 1e-3 of the
  // largest displacement for cond(K) <= 1e7.
  const std::string geo   = std::string(CFM_TEST_DATA) + "/patch_square.geo";
  const std::string cache = (std::filesystem::temp_directory_path() / "cfm-test-meshes").string();
  const auto mesh = mesh::read_gmsh(mesh::mesh_geo_file(geo, cache), 1.0);
  const auto reference = patch(mesh, 1e3);
  double     largest   = 0;
  for (const double u : reference.displacement)
    largest = std::max(largest, std::abs(u));
  for (const auto &[method, bound] : {std::pair<std::string, double>{"amesos-klu", 1e-9},
                                      std::pair<std::string, double>{"amesos-mumps", 1e-9},
                                      std::pair<std::string, double>{"cg-ml", 1e-3}})
    {
      dynamics::StaticOptions options;
      options.method    = method;
      options.tolerance = 1e-10;
      const auto r      = patch(mesh, 1e3, options);
      double     worst  = 0;
      for (std::size_t d = 0; d < r.displacement.size(); ++d)
        worst = std::max(worst, std::abs(r.displacement[d] - reference.displacement[d]));
      test::report("  %-10s: %u iterations, residual %.2e, max |u - u_cholmod| %.2e of %.2e m",
                   method.c_str(), r.iterations, r.residual, worst, largest);
      EXPECT_LE(worst, bound * largest) << method;
      EXPECT_NEAR(r.modulus_deviation, reference.modulus_deviation, 1e-6) << method;
      if (method == "cg-ml")
        {
          EXPECT_GT(r.iterations, 0u);
        }
    }
  dynamics::StaticOptions bad;
  bad.method = "gauss-seidel";
  EXPECT_THROW(patch(mesh, 1e3, bad), std::runtime_error);
}
