// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// Contact friction (issue 3): a block on an incline. The incline is a horizontal
// base under gravity tilted by theta, g (sin theta, -cos theta): the block slides
// at a = g (sin theta - tan phi cos theta) when tan theta > tan phi, and does not
// creep when tan theta < tan phi.
#include "../support/run_helpers.h"
#include "../support/test_meshes.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace cfm;

namespace
{
  constexpr double g = 9.81, phi_deg = 20;

  struct Slide
  {
    double acceleration;  ///< least-squares slope of the block's mean x velocity, 2nd half [m/s^2]
    double creep;         ///< the block's mean x displacement over the 2nd half [m]
    double energy_error;  ///< largest, after the first millisecond
    double penetration;   ///< largest, per edge length
    double friction_work; ///< [J]
  };

  /// Base 0.1 x 0.01 m (fixed at its bottom), block 0.02 x 0.01 m resting on it, both
  /// elastic (E = 1 GPa), 20 ms under the tilted gravity.
  Slide slide(const double theta_deg, const double local_damping)
  {
    auto       mesh = test::rectangle(40, 4, 0.1, 0.01, true);
    const auto blk  = test::rectangle(8, 4, 0.02, 0.01, true);
    const auto off  = unsigned(mesh.vertices.size());
    for (auto v : blk.vertices)
      mesh.vertices.push_back({v[0] + 0.02, v[1] + 0.01});
    for (auto t : blk.triangles)
      mesh.triangles.push_back({t[0] + off, t[1] + off, t[2] + off});
    mesh.cell_region.resize(mesh.triangles.size(), mesh.cell_region.front());
    model::ModelSpec spec;
    spec.thickness   = 0.01;
    spec.regions     = {test::region("body", model::RegionType::elastic, 1e9, 0.25, 2500)};
    const auto model = model::build_model(mesh, spec);

    dynamics::SolverSettings s;
    const double theta       = theta_deg * M_PI / 180, end = 0.02;
    s.end_time               = end;
    s.body_force             = {g * std::sin(theta), -g * std::cos(theta)};
    s.contact                = true;
    s.contact_friction_angle = phi_deg * M_PI / 180;
    s.local_damping          = local_damping;
    s.boundary_conditions.push_back(test::condition("bottom", dynamics::BoundaryKind::fixed));
    dynamics::ExplicitSolver solver(model, std::move(s));
    const auto  steps = std::size_t(end / solver.time_step());
    const auto &vel   = solver.velocity();
    const auto &u     = solver.displacement();
    auto block_mean = [&](const std::vector<double> &field) {
      double sum = 0, mass = 0;
      for (std::size_t k = 0; k < model.n_nodes; ++k)
        if (model.reference_position[2 * k + 1] > 0.0100001)
          sum += model.mass[k] * field[2 * k], mass += model.mass[k];
      return sum / mass;
    };
    double st = 0, sv = 0, stt = 0, stv = 0, count = 0, x_half = 0, max_error = 0;
    for (std::size_t n = 0; n < steps; ++n)
      {
        const bool measure = n % 100 == 0;
        solver.step(measure);
        // (The first millisecond is left out of the largest energy error: the
        // energies are then 1e-10 J, and a few contact entries at a finite gap,
        // k g^2/2 each, are 1 % of that.)
        if (measure && n > steps / 20)
          max_error = std::max(max_error, solver.measurements().energy_error);
        if (n == steps / 2)
          x_half = block_mean(u);
        if (n < steps / 2 || n % 20 != 0)
          continue;
        const double t = solver.time(), v = block_mean(vel);
        st += t, sv += v, stt += t * t, stv += t * v, count += 1;
      }
    const auto *cs = solver.contact_statistics();
    return {(count * stv - st * sv) / (count * stt - st * st), block_mean(u) - x_half, max_error,
            cs->max_penetration_per_edge, solver.measurements().interface_dissipated};
  }
} // namespace

TEST(Incline, BlockSlidesAtTheCoulombAcceleration)
{
  const double theta = 30, phi = phi_deg * M_PI / 180;
  const double expected = g * (std::sin(theta * M_PI / 180) - std::tan(phi) * std::cos(theta * M_PI / 180));
  const auto   r        = slide(theta, 0.0);
  test::report("block on an incline, phi = %.0f deg, theta = %.0f deg: a = %.4f m/s^2 (Coulomb "
               "%.4f, %+.2f %%), energy error <= %.1e, friction work %.3e J, penetration <= %.1e "
               "of an edge", phi_deg, theta, r.acceleration, expected,
               100 * (r.acceleration / expected - 1), r.energy_error, r.friction_work, r.penetration);
  EXPECT_NEAR(r.acceleration / expected, 1, 0.01); // the 1 %
  EXPECT_GT(r.friction_work, 0.0);
  // Sliding books its work: mu N x distance, here ~1e-5 J against ~1e-6 J stored.
  EXPECT_LT(r.energy_error, 0.01);
}

TEST(Incline, BlockSticksBelowTheFrictionAngle)
{
  // Gravity switched on at t = 0 sets the undamped block ringing on its contact
  // springs with an amplitude of its static deflection: the normal force swings
  // between ~0 and 2 mg and the block walks down in the instants it is unloaded
  // (a real effect of vibration). Sticking is a static question, so it is asked of
  // a damped block (local damping, Eq 4-23): once it has settled it must not move
  // more than its elastic slip, mu N / k per node ~ 1e-9 m.
  const auto r = slide(15, 0.7);
  test::report("block on an incline, phi = %.0f deg, theta = 15 deg (damped): displacement over "
               "the last 10 ms %.2e m, a = %.2e m/s^2", phi_deg, r.creep, r.acceleration);
  EXPECT_LT(std::abs(r.creep), 1e-8);
  // The same damped block at 30 deg does slide: the check above can fail.
  EXPECT_GT(slide(30, 0.7).creep, 1e-6);
}
