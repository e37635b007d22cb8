// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// Quasi-static controls (doc/quasi-static.md):
// - mass scaling by f is, step for step, the unscaled run at sqrt(f) x the loading
//   speed (M f u'' = F(u) + local damping, with t = sqrt(f) s, is M u_ss = F(u) +
//   damping: local damping is a fraction of the force, free of mass and time), and
//   gravity keeps the physical weight;
// - staged loading holds the loads while the bodies relax, and each relaxed stage
//   is the static solution for the loads of its loading time (the implicit solver,
//   an independent computation);
// - the quasi-static guard (kinetic energy, damping work) judges the loading, not
//   the first contact or the failure.
#include "../support/run_helpers.h"
#include "../support/test_meshes.h"

#include <cfm/dynamics/energy_monitor.h>
#include <cfm/dynamics/static_solver.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

using namespace cfm;

namespace
{
  constexpr double E = 10e9, nu = 0.25, rho = 2500, L = 0.1, thickness = 0.02;

  model::Model block(const std::shared_ptr<const laws::Law> &law, const double mass_scaling = 1)
  {
    const auto       mesh = test::rectangle(8, 8, L, L);
    model::ModelSpec spec;
    spec.thickness    = thickness;
    spec.mass_scaling = mass_scaling;
    spec.regions      = {test::region("body", model::RegionType::breakable, E, nu, rho)};
    spec.interface_materials = {{"body", "body", law}};
    return model::build_model(mesh, spec);
  }

  std::size_t boundary(const model::Model &model, const std::string &name)
  {
    for (std::size_t b = 0; b < model.boundaries.size(); ++b)
      if (model.boundaries[b].name == name)
        return b;
    throw std::invalid_argument(name);
  }

  double largest(const std::vector<double> &x)
  {
    double m = 0;
    for (const double v : x)
      m = std::max(m, std::abs(v));
    return m;
  }

  constexpr double h = L / 8, k = 20 * E / h; // interface stiffness, 20 E/h
} // namespace

namespace
{
  struct Pull
  {
    dynamics::Measurements fast, slow; ///< unscaled at 10 v; masses x100 at v
    double      max_du, max_u;
    double      dt_ratio;
    std::size_t top; ///< the boundary index of "top"
  };

  /// The block pulled at its top to 1e-4 m (bulk strain 1e-3, 10 MPa; the CFM
  /// law's exponential hardening carries it, t_c = 30 MPa: a nonlinear path),
  /// once unscaled at 10 v and once with masses x100 at v (sqrt(100) = 10), the
  /// ramps in proportion.
  Pull pull(const double speed, const double damping)
  {
    const auto law      = test::cfm_law(k, 0.5 * k, 30e6, 60e6, 30, 200);
    const auto unscaled = block(law), scaled = block(law, 100);
    auto settings = [&](const double v, const double ramp) {
      dynamics::SolverSettings s;
      s.end_time      = 1;
      s.local_damping = damping;
      s.boundary_conditions.push_back(test::condition("bottom", dynamics::BoundaryKind::fixed));
      s.boundary_conditions.push_back(test::condition(
        "top", dynamics::BoundaryKind::velocity, "",
        std::to_string(v) + " * min(t / " + std::to_string(ramp) + ", 1)"));
      return s;
    };
    dynamics::ExplicitSolver fast(unscaled, settings(10 * speed, 2e-5));
    dynamics::ExplicitSolver slow(scaled, settings(speed, 2e-4));
    const std::size_t steps = std::size_t(std::ceil(1e-4 / (10 * speed) / fast.time_step()));
    for (std::size_t n = 0; n <= steps; ++n)
      {
        fast.step(n == steps);
        slow.step(n == steps);
      }
    double du = 0;
    for (std::size_t i = 0; i < fast.displacement().size(); ++i)
      du = std::max(du, std::abs(fast.displacement()[i] - slow.displacement()[i]));
    const auto top = boundary(unscaled, "top");
    test::report("pull at %g m/s scaled x100 vs %g m/s, damping %g, %zu steps: top force %.8g / "
                 "%.8g N, max |du| %.2e of %.2e m, kinetic %.6g / %.6g J",
                 speed, 10 * speed, damping, steps, fast.measurements().boundary_force[top][1],
                 slow.measurements().boundary_force[top][1], du, largest(fast.displacement()),
                 fast.measurements().kinetic, slow.measurements().kinetic);
    return {fast.measurements(), slow.measurements(), du, largest(fast.displacement()),
            slow.time_step() / fast.time_step(), top};
  }
} // namespace

TEST(MassScaling, IsTheUnscaledRunAtSqrtFTimesTheLoadingSpeed)
{
  // Undamped, M f u'' = F(u) with t = sqrt(f) s is M u_ss = F(u): the same
  // equations step for step, equal to round-off (the two runs multiply the same
  // numbers in another order: dt x 10, v / 10).
  const auto r   = pull(0.01, 0);
  const auto top = r.top;
  EXPECT_NEAR(r.dt_ratio, 10.0, 1e-12);
  EXPECT_LT(r.max_du, 1e-9 * r.max_u);
  EXPECT_NEAR(r.slow.boundary_force[top][1], r.fast.boundary_force[top][1],
              1e-9 * std::abs(r.fast.boundary_force[top][1]));
  // The kinetic energy is the same: (f M) (v / sqrt f)^2 / 2.
  EXPECT_NEAR(r.slow.kinetic, r.fast.kinetic, 1e-9 * r.fast.kinetic);
  EXPECT_NEAR(r.slow.bulk_elastic, r.fast.bulk_elastic, 1e-9 * r.fast.bulk_elastic);
}

TEST(MassScaling, DampedRunsAgreeInWhatIsQuasiStatic)
{
  // Local damping switches with the sign of each velocity (Eq 4-23), so a
  // round-off difference at a zero crossing becomes one of the damping force: a
  // damped dynamic pull (1 m/s) drifts apart by ~1 % in the force at an instant.
  // Slow enough to be quasi-static (0.01 m/s: 1e4 wave transits of the pull),
  // the force is the displacement's and the runs agree to what round-off leaves
  // of the damping's sign switches: a 1e-14 change of k_t moves the two runs'
  // forces from 2e-4 to 3.4e-3 apart (and the law's kernel of issue 10, the same
  // law with other rounding, 1.8e-3); their mean over the last 5 % of the pull is
  // as far apart, so the offset is the path's, not an instant's. 1e-2: a margin
  // of 3 over the largest seen.
  const auto r   = pull(0.001, 0.8);
  const auto top = r.top;
  EXPECT_NEAR(r.slow.boundary_force[top][1], r.fast.boundary_force[top][1],
              1e-2 * std::abs(r.fast.boundary_force[top][1]));
  // The nodes' displacements carry what is left of the dynamics (9e-4 of the
  // largest seen): 3e-3 is the bound.
  EXPECT_LT(r.max_du, 3e-3 * r.max_u);
}

TEST(MassScaling, KeepsThePhysicalWeight)
{
  const auto model = block(test::springs(k, k), 100);
  dynamics::SolverSettings s;
  s.end_time      = 1;
  s.local_damping = 0.8;
  s.body_force    = {0, -9.81};
  s.boundary_conditions.push_back(test::condition("bottom", dynamics::BoundaryKind::fixed));
  dynamics::ExplicitSolver solver(model, std::move(s));
  for (int n = 0; n < 20000; ++n)
    solver.step(n == 19999);
  const double weight = rho * L * L * thickness * 9.81; // the physical rho V g
  const auto  &m      = solver.measurements();
  test::report("gravity with masses x100: weight %.6g N, support %.6g N, balance error %.1e",
               weight, m.boundary_force[boundary(model, "bottom")][1], m.energy_error);
  EXPECT_NEAR(m.boundary_force[boundary(model, "bottom")][1], weight, 1e-4 * weight);
  EXPECT_LT(m.energy_error, 1e-3);
}

TEST(StagedLoading, HoldsTheLoadsWhileRelaxingAndEachStageIsTheStaticSolution)
{
  const auto       model = block(test::springs(k, 0.5 * k));
  constexpr double speed = 0.01, stage = 2e-4, tolerance = 1e-5; // 2 um per stage
  dynamics::SolverSettings s;
  s.end_time      = 1;
  s.local_damping = 0.8;
  s.boundary_conditions.push_back(test::condition("bottom", dynamics::BoundaryKind::fixed));
  s.boundary_conditions.push_back(
    test::condition("top", dynamics::BoundaryKind::velocity, "", "-0.01"));
  s.staged.stage_duration       = stage;
  s.staged.tolerance            = tolerance;
  s.staged.max_relaxation_steps = 100000;
  dynamics::ExplicitSolver solver(model, std::move(s));
  const unsigned top_node = model.boundary("top").nodes[0];
  std::size_t    held = 0, moved_while_held = 0;
  while (!(solver.staged_statistics().stages == 3 && !solver.relaxing()))
    {
      ASSERT_LT(solver.steps_done(), 1000000u) << "the relaxations do not end";
      const bool   holding = solver.relaxing();
      const double before  = solver.displacement()[2 * top_node + 1];
      solver.step(false);
      if (holding)
        held += 1, moved_while_held += solver.displacement()[2 * top_node + 1] != before;
    }
  const auto  &st   = solver.staged_statistics();
  const double tau  = solver.loading_time();
  const double u_top = -speed * tau;
  test::report("staged: 3 stages of %.0f steps, %zu relaxation steps (longest %zu), loading "
               "time %.6g s, top at %.6g m, final ratio %.2e",
               stage / solver.time_step(), st.relaxation_steps, st.most_relaxation_steps, tau,
               solver.displacement()[2 * top_node + 1], solver.measurements().unbalanced_force_ratio);
  EXPECT_EQ(st.unconverged, 0u);
  EXPECT_EQ(held, st.relaxation_steps);
  EXPECT_EQ(moved_while_held, 0u) << "a prescribed dof moved during a relaxation";
  // The clock ran three stages: 3 x round(stage / dt) steps.
  EXPECT_EQ(solver.loading_steps_done(), 3 * std::size_t(std::llround(stage / solver.time_step())));
  EXPECT_NEAR(solver.displacement()[2 * top_node + 1], u_top, 1e-12 * std::abs(u_top));
  EXPECT_LE(solver.measurements().unbalanced_force_ratio, tolerance);

  // The static solution for the same supports and top displacement.
  std::vector<std::pair<unsigned, double>> constraints;
  for (const unsigned n : model.boundary("bottom").nodes)
    constraints.push_back({2 * n, 0.0}), constraints.push_back({2 * n + 1, 0.0});
  for (const unsigned n : model.boundary("top").nodes)
    constraints.push_back({2 * n + 1, u_top});
  const auto   exact = dynamics::solve_linear_static(model, std::vector<double>(2 * model.n_nodes, 0.0), constraints);
  std::vector<double> error(exact.displacement.size());
  for (std::size_t i = 0; i < error.size(); ++i)
    error[i] = solver.displacement()[i] - exact.displacement[i];
  test::report("relaxed vs static: max |u - u_static| %.2e of max |u_static| %.2e m",
               largest(error), largest(exact.displacement));
  // An rms unbalanced force of 1e-5 of the nodal forces leaves the displacement
  // within ~1e-4 of the static one on this 8 x 8 block (its stiffest and softest
  // modes ~ 1e2 apart); 1e-3 is the bound.
  EXPECT_LT(largest(error), 1e-3 * largest(exact.displacement));
}

TEST(QuasiStaticGuard, JudgesTheLoadingNotTheFirstContactOrTheFailure)
{
  dynamics::QuasiStaticGuard guard(0.01, 0.02);
  auto sample = [&](double t, double stored, double kinetic, double damping, double work) {
    dynamics::Measurements m;
    m.time = t, m.bulk_elastic = stored, m.kinetic = kinetic, m.external_work = work;
    m.damping_dissipated = damping;
    guard.update(m);
  };
  sample(1, 1e-4, 1e-4, 1e-4, 2e-4); // first contact: stored < 5 % of the peak
  sample(2, 0.5, 1e-3, 0.01, 1.0);   // loading: KE 0.1 %, damping 1 %
  sample(3, 1.0, 2e-3, 0.03, 2.0);   // the peak: 0.1 %, 1.5 %
  sample(4, 0.2, 1.5, 0.5, 2.0);     // failure: the stored energy went into motion
  EXPECT_LT(guard.verdict(0).exceeded_at, 0);
  EXPECT_DOUBLE_EQ(guard.verdict(0).largest, 1e-3);
  EXPECT_LT(guard.verdict(1).exceeded_at, 0);
  EXPECT_DOUBLE_EQ(guard.verdict(1).largest, 0.015);
  sample(5, 1.1, 0.1, 0.2, 4.0);     // loaded again past the old peak: 2.5 %, 5 %
  EXPECT_DOUBLE_EQ(guard.verdict(0).exceeded_at, 5);
  EXPECT_DOUBLE_EQ(guard.verdict(0).largest, 0.025);
  EXPECT_DOUBLE_EQ(guard.verdict(1).exceeded_at, 5);
  EXPECT_DOUBLE_EQ(guard.verdict(1).largest, 0.05);
}
