// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// Rigid loading tools (issue 3): a frictionless platen compressing an elastic block
// against the analytic uniaxial response, by prescribed velocity and by a force
// servo (a rigid platen of given mass under a prescribed force).
#include "../support/run_helpers.h"
#include "../support/test_meshes.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace cfm;

namespace
{
  constexpr double E = 1e9, nu = 0.25, rho = 2500, W = 0.02, H = 0.04, thickness = 0.01;

  /// Block W x H (8 x 16 squares) on rollers at its bottom (y fixed; nothing pushes
  /// it in x), a platen over its top: plane stress, uniaxial, sigma_yy = E delta / H.
  dynamics::ExplicitSolver make_solver(const model::Model &model, dynamics::ToolSettings platen,
                                       const double end_time)
  {
    dynamics::SolverSettings s;
    s.end_time          = end_time;
    s.contact           = true;
    s.contact_stiffness = 100 * E * thickness; // series compliance 1/(9 k): 5.5e-4 of the block's
    s.boundary_conditions.push_back(test::condition("bottom", dynamics::BoundaryKind::displacement, "", "0"));
    platen.name     = "platen";
    platen.vertices = {{-0.01, H}, {W + 0.01, H}, {W + 0.01, H + 0.01}, {-0.01, H + 0.01}};
    s.tools.push_back(std::move(platen));
    return dynamics::ExplicitSolver(model, std::move(s));
  }

  model::Model block()
  {
    model::ModelSpec spec;
    spec.thickness = thickness;
    spec.regions   = {test::region("body", model::RegionType::elastic, E, nu, rho)};
    return model::build_model(test::rectangle(8, 16, W, H, true), spec);
  }

  // Block stiffness and the contact springs in series (9 top nodes, k each).
  const double block_stiffness = E * W * thickness / H;
  const double series          = 1 / (1 / block_stiffness + 1 / (9 * 100 * E * thickness));
} // namespace

TEST(Tools, VelocityPlatenCompressesABlockUniaxially)
{
  // The platen comes down by delta = 1e-5 m with v = -2 (delta/T) sin^2(pi t/T),
  // starting and ending at rest, over T = 100 wave transits of the block, then holds.
  const auto   model = block();
  const double c = std::sqrt(E / rho), T = 100 * H / c, delta = 1e-5;
  dynamics::ToolSettings platen;
  platen.motion = dynamics::ToolMotion::velocity;
  platen.velocity[1].emplace("t < " + std::to_string(T) + " ? -2 * " + std::to_string(delta / T) +
                             " * sin(pi * t / " + std::to_string(T) + ")^2 : 0");
  auto       solver = make_solver(model, std::move(platen), 1.2 * T);
  const auto steps  = std::size_t(1.2 * T / solver.time_step());
  double     max_error = 0;
  for (std::size_t n = 0; n <= steps; ++n)
    {
      solver.step(n % 200 == 0 || n == steps);
      if (n % 200 == 0 && solver.time() > 0.2 * T)
        max_error = std::max(max_error, solver.measurements().energy_error);
    }
  const auto  &r        = solver.measurements();
  const double expected = -series * delta; // the platen's push on the block, y
  test::report("velocity platen, block %g x %g m: platen displacement %.4e m (prescribed %.4e), "
               "push %.5g N (uniaxial with contact springs in series %.5g N, %+.3f %%), work "
               "%.4e J (F delta / 2 = %.4e J), energy error <= %.1e",
               W, H, r.tool_displacement[0][1], -delta, r.tool_force[0][1], expected,
               100 * (r.tool_force[0][1] / expected - 1), r.tool_work[0], 0.5 * series * delta * delta,
               max_error);
  EXPECT_NEAR(r.tool_displacement[0][1], -delta, 1e-3 * delta);
  // 1 %: the dynamic residue of a ramp over 100 transits (measured 0.005 %).
  EXPECT_NEAR(r.tool_force[0][1] / expected, 1, 0.01);
  EXPECT_NEAR(r.tool_work[0] / (0.5 * series * delta * delta), 1, 0.01);
  EXPECT_LT(max_error, 0.01);
  EXPECT_NEAR(r.tool_force[0][0], 0, 1e-6 * std::abs(expected)); // frictionless, symmetric
}

TEST(Tools, ForceServoSettlesAtTheStaticDisplacement)
{
  // A platen of the block's mass pushed by F = F0 sin^2 ramp over 50 periods of the
  // platen on the block, then held: it must come to rest at F0 / stiffness.
  const auto   model = block();
  const double F0 = 1000, mass = rho * W * H * thickness;
  const double period = 2 * M_PI * std::sqrt(mass / series), T = 50 * period;
  dynamics::ToolSettings platen;
  platen.motion = dynamics::ToolMotion::force;
  platen.mass   = mass;
  platen.force[1].emplace("t < " + std::to_string(T) + " ? -" + std::to_string(F0) +
                          " * sin(0.5 * pi * t / " + std::to_string(T) + ")^2 : -" + std::to_string(F0));
  auto       solver = make_solver(model, std::move(platen), 1.5 * T);
  const auto steps  = std::size_t(1.5 * T / solver.time_step());
  double     mean = 0, count = 0;
  for (std::size_t n = 0; n <= steps; ++n)
    {
      const bool late = n > std::size_t(1.25 * T / solver.time_step());
      solver.step(late);
      if (late)
        mean += solver.measurements().tool_displacement[0][1], count += 1;
    }
  mean /= count;
  const double expected = -F0 / series;
  test::report("force servo, F0 = %g N, platen mass %.3g kg: mean displacement over the last "
               "quarter %.5e m (F0 / stiffness %.5e m, %+.3f %%), push %.5g N",
               F0, mass, mean, expected, 100 * (mean / expected - 1),
               solver.measurements().tool_force[0][1]);
  EXPECT_NEAR(mean / expected, 1, 0.01);
}

TEST(Tools, RigidBoundaryServoSettlesAtTheUniaxialDisplacement)
{
  // A Type = rigid boundary: the block's top nodes bonded to one body that does not
  // rotate, free in x (no force) and loaded in y by F = F0 sin^2 ramp over 50
  // periods, with local damping 0.3. With nu = 0 the bonded top does not restrain
  // anything, so the exact answer is uniaxial: delta = F0 H / (E W t), the same at
  // every top node (a CST mesh is exact for uniform stress).
  model::ModelSpec spec;
  spec.thickness    = thickness;
  spec.regions      = {test::region("body", model::RegionType::elastic, E, 0.0, rho)};
  const auto model  = model::build_model(test::rectangle(8, 16, W, H, true), spec);
  const double F0   = 1000, stiffness = E * W * thickness / H, mass = rho * W * H * thickness;
  const double period = 2 * M_PI * std::sqrt(mass / stiffness), T = 50 * period;
  dynamics::SolverSettings s;
  s.end_time      = 1.5 * T;
  s.local_damping = 0.3;
  s.boundary_conditions.push_back(test::condition("bottom", dynamics::BoundaryKind::displacement, "", "0"));
  dynamics::BoundaryCondition top;
  top.boundary = "top";
  top.kind     = dynamics::BoundaryKind::rigid;
  top.force[1].emplace("t < " + std::to_string(T) + " ? -" + std::to_string(F0) +
                       " * sin(0.5 * pi * t / " + std::to_string(T) + ")^2 : -" + std::to_string(F0));
  s.boundary_conditions.push_back(std::move(top));
  dynamics::ExplicitSolver solver(model, std::move(s));
  const auto steps = std::size_t(1.5 * T / solver.time_step());
  double     max_error = 0;
  for (std::size_t n = 0; n <= steps; ++n)
    {
      solver.step(n % 100 == 0 || n == steps);
      if (n % 100 == 0 && solver.time() > 0.2 * T)
        max_error = std::max(max_error, solver.measurements().energy_error);
    }
  const auto  &r = solver.measurements();
  unsigned     top_index = 0;
  while (model.boundaries[top_index].name != "top")
    ++top_index;
  // Every node of the top moved by the same amount (one rigid body).
  double spread = 0;
  const auto &u = solver.displacement();
  const unsigned first = model.boundaries[top_index].nodes.front();
  for (const unsigned n : model.boundaries[top_index].nodes)
    spread = std::max({spread, std::abs(u[2 * n] - u[2 * first]),
                       std::abs(u[2 * n + 1] - u[2 * first + 1])});
  const double expected = -F0 / stiffness;
  test::report("rigid servo boundary, F0 = %g N: top displacement %.5e m (F0 H/(E W t) = %.5e m, "
               "%+.3f %%), reaction %.5g N, spread over the top nodes %.1e m, x drift %.1e m, "
               "energy error <= %.1e",
               F0, r.boundary_displacement[top_index][1], expected,
               100 * (r.boundary_displacement[top_index][1] / expected - 1),
               r.boundary_force[top_index][1], spread, r.boundary_displacement[top_index][0],
               max_error);
  // 0.5 %: the damped dynamic residue 0.5 T after a ramp over 50 periods.
  EXPECT_NEAR(r.boundary_displacement[top_index][1] / expected, 1, 0.005);
  EXPECT_NEAR(r.boundary_force[top_index][1] / -F0, 1, 0.005); // what the body exerts
  EXPECT_EQ(spread, 0.0);
  // Nothing pushes in x (nu = 0): only round-off moves the body sideways.
  EXPECT_LT(std::abs(r.boundary_displacement[top_index][0]), 1e-6 * std::abs(expected));
  EXPECT_LT(max_error, 1e-3); // the load's work = stored + damped
}
