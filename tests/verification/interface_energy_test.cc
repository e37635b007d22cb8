// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// Verification (d): pulling one interface apart dissipates G_f x its area, and the
// run's energy balance books the same amount.
#include "../support/run_helpers.h"
#include "../support/test_meshes.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace cfm;

TEST(InterfaceEnergy, PullingAnInterfaceApartDissipatesTheFractureEnergy)
{
  constexpr double E = 10e9, rho = 2500, h = 0.01, thickness = 0.01;
  constexpr double t_c = 5e6, G_f = 50;
  // Two squares; the left is region a, the right region b, both breakable. The a-b
  // edge carries the tested law; the diagonals are 5x stronger and never soften.
  const auto mesh = test::rectangle(2, 1, 2 * h, h, false, [](double x, double) {
    return x < h ? std::string("a") : std::string("b");
  });
  model::ModelSpec spec;
  spec.thickness = thickness;
  spec.regions   = {test::region("a", model::RegionType::breakable, E, 0.2, rho),
                    test::region("b", model::RegionType::breakable, E, 0.2, rho)};
  const double k = 100 * E / h;
  const auto   strong = test::cfm_law(k, k, 5 * t_c, 5 * t_c, 30, 5 * G_f);
  spec.interface_materials = {{"a", "a", strong},
                              {"b", "b", strong},
                              {"a", "b", test::cfm_law(k, k, t_c, t_c, 30, G_f)}};
  const auto model = model::build_model(mesh, spec);

  dynamics::SolverSettings s;
  s.end_time = 4e-3;
  s.boundary_conditions.push_back(test::condition("left", dynamics::BoundaryKind::fixed));
  // 0.01 m/s after a 0.2 ms ramp: quasi-static (wave speed ~2000 m/s), and the bulk
  // (E t ~ 1e8 N/m) is stiffer than the softening interface (2.5e7 N/m): no snap-back.
  s.boundary_conditions.push_back(test::condition(
    "right", dynamics::BoundaryKind::velocity, "0.01 * min(t / 2e-4, 1)", "0"));
  dynamics::ExplicitSolver solver(model, std::move(s));
  const auto n_steps = std::size_t(4e-3 / solver.time_step());
  for (std::size_t k = 0; k + 1 < n_steps; ++k)
    solver.step(false);
  solver.step(true);
  const auto &m = solver.measurements();

  unsigned broken_ab = 0, damaged_diagonal = 0;
  for (std::size_t p = 0; p < model.n_interface_points; ++p)
    {
      const auto &law = *model.laws[model.point_law[p]];
      if (model.law_names[model.point_law[p]] == "a-b")
        broken_ab += solver.history(p).broken ? 1 : 0;
      else if (law.damage(solver.history(p)) > 0)
        ++damaged_diagonal;
    }
  const double expected = G_f * h * thickness; // G_f x interface area
  const double balance  = m.external_work - m.kinetic - m.bulk_elastic - m.interface_elastic;
  test::report("one interface pulled apart: G_f A = %.6e J, law booked %.6e J (rel %.2e), "
                  "balance W - K - U = %.6e J (rel %.2e)", expected, m.interface_dissipated,
                  std::abs(m.interface_dissipated - expected) / expected, balance,
                  std::abs(balance - m.interface_dissipated) / expected);
  EXPECT_EQ(broken_ab, 2u);        // both interface points of the a-b edge failed
  EXPECT_EQ(damaged_diagonal, 0u); // nothing else dissipated
  // Issue's bound 0.5 %: the booking is exact per point (Eq 5-11); the balance
  // differs by the O(dt^2) work error of central differences.
  EXPECT_LT(std::abs(m.interface_dissipated - expected) / expected, 5e-3);
  EXPECT_LT(std::abs(balance - m.interface_dissipated) / expected, 5e-3);
}

TEST(InterfaceEnergy, AnInterfaceBetweenElasticRegionsIsTheirSharedBoundary)
{
  // The same pull with both squares elastic: `Interface a-b` between elastic
  // regions splits their shared boundary (one edge, two points) and nothing else;
  // it dissipates G_f x its area as a breakable pair does.
  constexpr double E = 10e9, rho = 2500, h = 0.01, thickness = 0.01;
  constexpr double t_c = 5e6, G_f = 50;
  const auto mesh = test::rectangle(2, 1, 2 * h, h, false, [](double x, double) {
    return x < h ? std::string("a") : std::string("b");
  });
  model::ModelSpec spec;
  spec.thickness = thickness;
  spec.regions   = {test::region("a", model::RegionType::elastic, E, 0.2, rho),
                    test::region("b", model::RegionType::elastic, E, 0.2, rho)};
  const double k = 100 * E / h;
  spec.interface_materials = {{"a", "b", test::cfm_law(k, k, t_c, t_c, 30, G_f)}};
  const auto model = model::build_model(mesh, spec);
  ASSERT_EQ(model.n_interface_points, 2u);
  // 2 x 2 mesh vertices on x = 0, h, 2h: the two on x = h have a node on each side.
  EXPECT_EQ(model.n_nodes, 6u + 2u);

  dynamics::SolverSettings s;
  s.end_time = 4e-3;
  s.boundary_conditions.push_back(test::condition("left", dynamics::BoundaryKind::fixed));
  s.boundary_conditions.push_back(test::condition(
    "right", dynamics::BoundaryKind::velocity, "0.01 * min(t / 2e-4, 1)", "0"));
  dynamics::ExplicitSolver solver(model, std::move(s));
  const auto n_steps = std::size_t(4e-3 / solver.time_step());
  for (std::size_t k = 0; k + 1 < n_steps; ++k)
    solver.step(false);
  solver.step(true);
  const auto  &m        = solver.measurements();
  const double expected = G_f * h * thickness;
  EXPECT_EQ(m.broken, 2u);
  // As above: exact booking, O(dt^2) balance.
  EXPECT_LT(std::abs(m.interface_dissipated - expected) / expected, 5e-3);

  // An interface inside one elastic region has nowhere to go: unused (the scene
  // reader warns), the model the same.
  spec.interface_materials = {{"a", "a", test::cfm_law(k, k, t_c, t_c, 30, G_f)},
                              {"a", "b", test::cfm_law(k, k, t_c, t_c, 30, G_f)}};
  EXPECT_EQ(model::build_model(mesh, spec).n_interface_points, 2u);
}
