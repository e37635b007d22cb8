// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// Loads that follow the body (issue 3): a square block under a confining pressure
// on all four sides, spinning freely through a quarter turn, keeps the hydrostatic
// state sigma_xx = sigma_yy = -p and its spin. Fixed-direction tractions of the
// same initial value, shown beside it, turn into a shearing couple.
#include "../support/run_helpers.h"
#include "../support/test_meshes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

using namespace cfm;

namespace
{
  constexpr double E = 10e9, nu = 0.25, rho = 2500, L = 0.04, p = 1e7, w = 200;

  struct Result
  {
    double mean_error, deviator, angle_deg, energy_error;
  };

  Result spin(const bool follower)
  {
    const auto       mesh = test::rectangle(8, 8, L, L, true);
    model::ModelSpec spec;
    spec.thickness = 0.01;
    spec.regions   = {test::region("body", model::RegionType::elastic, E, nu, rho)};
    const auto model = model::build_model(mesh, spec);

    dynamics::SolverSettings s;
    const double quarter_turn = M_PI / 2 / w;
    s.end_time                = quarter_turn;
    s.initial_velocity[0].emplace("-200 * (y - 0.02)");
    s.initial_velocity[1].emplace("200 * (x - 0.02)");
    // p ramped up over 0.2 ms (10 breathing periods): a sudden load would start an
    // O(p) breathing and put the trapezoidal work of the first step off by O(1).
    const std::string ramp = "1e7 * min(t / 2e-4, 1)";
    // Inward normals of the reference sides: left +x, right -x, bottom +y, top -y.
    const std::string side[4][3] = {{"left", ramp, "0"}, {"right", "-" + ramp, "0"},
                                    {"bottom", "0", ramp}, {"top", "0", "-" + ramp}};
    for (const auto &sd : side)
      {
        if (follower)
          {
            dynamics::BoundaryCondition bc;
            bc.boundary = sd[0];
            bc.kind     = dynamics::BoundaryKind::pressure;
            bc.pressure.emplace(ramp);
            s.boundary_conditions.push_back(std::move(bc));
          }
        else
          s.boundary_conditions.push_back(
            test::condition(sd[0], dynamics::BoundaryKind::traction, sd[1], sd[2]));
      }
    dynamics::ExplicitSolver solver(model, std::move(s));
    const auto steps = std::size_t(quarter_turn / solver.time_step());
    // Stresses averaged over the last fifth of the run (~70 breathing periods
    // L/c = 20 us: the sudden load starts a breathing about the equilibrium).
    std::vector<double> strain, stress;
    double              mean = 0, deviator = 0, samples = 0, energy_error = 0;
    for (std::size_t n = 0; n < steps; ++n)
      {
        const bool measure = n % 20 == 0;
        solver.step(measure);
        if (measure)
          energy_error = std::max(energy_error, solver.measurements().energy_error);
        if (n < 4 * steps / 5)
          continue;
        solver.cell_fields(strain, stress);
        for (std::size_t c = 0; c < model.n_cells; ++c)
          {
            mean += 0.5 * (stress[3 * c] + stress[3 * c + 1]);
            deviator += std::hypot(0.5 * (stress[3 * c] - stress[3 * c + 1]), stress[3 * c + 2]);
          }
        samples += model.n_cells;
      }
    // The rotation: the bottom edge's direction, from its end nodes.
    const auto  &u     = solver.displacement();
    const auto  &b     = model.boundary("bottom").nodes;
    unsigned     first = b.front(), last = b.front();
    for (const unsigned n : b)
      {
        if (model.reference_position[2 * n] < model.reference_position[2 * first])
          first = n;
        if (model.reference_position[2 * n] > model.reference_position[2 * last])
          last = n;
      }
    const double dx = model.reference_position[2 * last] + u[2 * last] -
                      model.reference_position[2 * first] - u[2 * first];
    const double dy = model.reference_position[2 * last + 1] + u[2 * last + 1] -
                      model.reference_position[2 * first + 1] - u[2 * first + 1];
    return {std::abs(mean / samples + p) / p, deviator / samples / p,
            std::atan2(dy, dx) * 180 / M_PI, energy_error};
  }
} // namespace

TEST(FollowerLoad, ConfinementFollowsARotatingBody)
{
  const auto f = spin(true), t = spin(false);
  test::report("quarter turn under p = 10 MPa on all sides: pressure (follower): mean stress "
               "error %.2e p, deviator %.2e p, turned %.1f deg, energy error %.1e; fixed "
               "tractions: %.2e p, %.2e p, %.1f deg",
               f.mean_error, f.deviator, f.angle_deg, f.energy_error, t.mean_error, t.deviator,
               t.angle_deg);
  // 2 %: the breathing left in the average and the centrifugal stresses
  // (rho w^2 L^2 / 8 = 2e4 Pa = 0.2 % p) are each below 1 %.
  EXPECT_LT(f.mean_error, 0.02);
  EXPECT_LT(f.deviator, 0.02);
  EXPECT_NEAR(f.angle_deg, 90, 1); // no torque from the load: the spin is kept
  EXPECT_LT(f.energy_error, 1e-3); // trapezoidal work of the ramp, 4e-4 measured
  // The fixed-direction tractions end up shearing the block (the test discriminates).
  EXPECT_GT(t.deviator, 0.2);
}
