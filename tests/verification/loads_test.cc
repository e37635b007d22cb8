// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// Loads, supports and local damping in the explicit solver: a damped block under
// a traction and a damped column under gravity settle to static equilibrium, where
// the support reaction balances the load; the energy balance, with the damping
// work booked, holds throughout.
#include "../support/run_helpers.h"
#include "../support/test_meshes.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace cfm;

namespace
{
  struct Settled
  {
    dynamics::Measurements m;
    double                 max_balance_error;
  };

  Settled settle(const model::Model &model, dynamics::SolverSettings s, const int steps)
  {
    dynamics::ExplicitSolver solver(model, std::move(s));
    double                   worst = 0;
    for (int k = 0; k < steps; ++k)
      {
        const bool measure = k % 500 == 0 || k == steps - 1;
        solver.step(measure);
        if (measure && k > 0)
          worst = std::max(worst, solver.measurements().energy_error);
      }
    return {solver.measurements(), worst};
  }

  model::Model block(const double k_over_E_h)
  {
    constexpr double E = 10e9, h = 0.1 / 8;
    const auto       mesh = test::rectangle(8, 8, 0.1, 0.1);
    model::ModelSpec spec;
    spec.thickness = 0.02;
    spec.regions   = {test::region("body", model::RegionType::breakable, E, 0.25, 2500)};
    spec.interface_materials = {
      {"body", "body", test::springs(k_over_E_h * E / h, k_over_E_h * E / h)}};
    return model::build_model(mesh, spec);
  }
} // namespace

std::size_t boundary_index(const model::Model &model, const std::string &name)
{
  for (std::size_t b = 0; b < model.boundaries.size(); ++b)
    if (model.boundaries[b].name == name)
      return b;
  throw std::invalid_argument(name);
}

TEST(Loads, TractionIsBalancedByTheSupportAndDampingWorkIsBooked)
{
  const auto model = block(20);
  dynamics::SolverSettings s;
  s.end_time      = 1;
  s.local_damping = 0.8; // Eq 4-23
  s.boundary_conditions.push_back(test::condition("left", dynamics::BoundaryKind::fixed));
  s.boundary_conditions.push_back(
    test::condition("right", dynamics::BoundaryKind::traction, "2e6", "0"));
  const auto r = settle(model, std::move(s), 20000);
  const double applied = 2e6 * 0.1 * 0.02; // sigma H thickness = 4000 N
  const auto   left = boundary_index(model, "left"), right = boundary_index(model, "right");
  test::report("traction 2 MPa on the right: applied %.6g N, left support %.6g N, damping "
               "work %.4g J, max balance error %.2e", r.m.boundary_force[right][0],
               r.m.boundary_force[left][0], r.m.damping_dissipated, r.max_balance_error);
  EXPECT_NEAR(r.m.boundary_force[right][0], applied, 1e-9 * applied);
  // Settled: the support balances the load (residual dynamics damped below 1e-4).
  EXPECT_NEAR(r.m.boundary_force[left][0], -applied, 1e-4 * applied);
  EXPECT_LT(r.m.kinetic, 1e-8 * r.m.bulk_elastic);
  EXPECT_GT(r.m.damping_dissipated, 0.0);
  // Input = stored + damping work: the trapezoid rule's error is O(dt^2), 1e-3 is loose.
  EXPECT_LT(r.max_balance_error, 1e-3);
  // Static elastic energy of a bar under end load: W = F u / 2 = stored; and the
  // damping took the other half of the load's work.
  EXPECT_NEAR(r.m.damping_dissipated, r.m.bulk_elastic + r.m.interface_elastic,
              2e-2 * r.m.bulk_elastic);
}

TEST(Loads, GravityIsCarriedByTheSupport)
{
  const auto model = block(20);
  dynamics::SolverSettings s;
  s.end_time      = 1;
  s.local_damping = 0.8;
  s.body_force    = {0, -9.81};
  s.boundary_conditions.push_back(test::condition("bottom", dynamics::BoundaryKind::fixed));
  const auto   r      = settle(model, std::move(s), 20000);
  const double weight = 2500 * 0.1 * 0.1 * 0.02 * 9.81; // rho V g
  const auto   bottom = boundary_index(model, "bottom");
  test::report("gravity: weight %.6g N, bottom support %.6g N, max balance error %.2e", weight,
               r.m.boundary_force[bottom][1], r.max_balance_error);
  EXPECT_NEAR(r.m.boundary_force[bottom][1], weight, 1e-4 * weight);
  EXPECT_NEAR(r.m.boundary_force[bottom][0], 0, 1e-4 * weight);
  EXPECT_LT(r.max_balance_error, 1e-3);
}

TEST(Loads, AReleasedVelocityBoundaryLetsTheBodyCoast)
{
  // A free elastic block pushed at 1 m/s (after a 5 us ramp: a sudden start books
  // the trapezoid of a velocity jump, 2 % here) by its left edge for 20 us, then
  // released (`Release time [s]`): from then on nothing acts on it, so its
  // momentum is constant (internal forces cancel) and the external work stops
  // growing; before, the support did work and gave it momentum.
  constexpr double E = 10e9, rho = 2500, L = 0.1;
  const auto       mesh = test::rectangle(16, 4, L, L / 4);
  model::ModelSpec spec;
  spec.thickness = 0.01;
  spec.regions   = {test::region("body", model::RegionType::elastic, E, 0.2, rho)};
  const auto model = model::build_model(mesh, spec);
  dynamics::SolverSettings s;
  s.end_time  = 100e-6;
  // The release books the support's last step by the trapezoid, an O(dt) share of
  // its work: at the stable step (16 steps to the release) the balance was off by
  // 1 %; at 20 ns (1000 steps), by less than 1e-3.
  s.time_step = 20e-9;
  auto push  = test::condition("left", dynamics::BoundaryKind::velocity, "min(t / 5e-6, 1)", "0");
  push.release_time = 20e-6;
  s.boundary_conditions.push_back(std::move(push));
  dynamics::ExplicitSolver solver(model, std::move(s));
  auto momentum = [&] {
    double p = 0;
    for (std::size_t n = 0; n < model.n_nodes; ++n)
      p += model.mass[n] * solver.velocity()[2 * n];
    return p;
  };
  double work_at_release = -1, momentum_at_release = 0, error_before = 0;
  const auto steps = std::size_t(100e-6 / solver.time_step());
  for (std::size_t k = 0; k < steps; ++k)
    {
      solver.step(true);
      if (solver.time() < 20e-6)
        error_before = std::max(error_before, solver.measurements().energy_error);
      if (solver.time() > 20e-6 + 2 * solver.time_step() && work_at_release < 0)
        work_at_release = solver.measurements().external_work, momentum_at_release = momentum();
    }
  const auto &m = solver.measurements();
  const double mass = rho * L * L / 4 * 0.01;
  test::report("released at 20 us: momentum %.6e then %.6e kg m/s (mass x 1 m/s = %.6e, the "
               "block moves as a whole plus its wave), external work %.6e then %.6e J; energy "
               "balance error %.2e before the release, %.2e at the end",
               momentum_at_release, momentum(), mass, work_at_release, m.external_work,
               error_before, m.energy_error);
  EXPECT_NEAR(momentum(), momentum_at_release, 1e-9 * std::abs(momentum_at_release));
  EXPECT_NEAR(m.external_work, work_at_release, 1e-9 * work_at_release);
  EXPECT_GT(momentum_at_release, 0.1 * mass); // the push gave it momentum
  EXPECT_LT(m.energy_error, 1e-3);
}
