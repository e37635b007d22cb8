// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// Verification (f): the stable time step bound. 0.9 x the bound stays bounded for
// 1e5 steps from a rough initial velocity that excites the highest modes; a step
// of 1.5 x the bound is refused with the bound in the message, and the value the
// message says to use is accepted.
#include "../support/run_helpers.h"
#include "../support/test_meshes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>

using namespace cfm;

namespace
{
  model::Model stiff_plate()
  {
    constexpr double E = 25.8e9, rho = 2650;
    const auto       mesh = test::rectangle(10, 10, 0.1, 0.1);
    model::ModelSpec spec;
    spec.regions = {test::region("body", model::RegionType::breakable, E, 0.25, rho)};
    const double k = 1e3 * E / 0.01; // k h / E = 1e3: interfaces dominate the bound
    spec.interface_materials = {{"body", "body", test::springs(k, 0.5 * k)}};
    return model::build_model(mesh, spec);
  }

  dynamics::SolverSettings settings(double dt)
  {
    dynamics::SolverSettings s;
    s.end_time  = 1;
    s.time_step = dt;
    // Node-to-node roughness: excites the whole spectrum up to the highest mode.
    s.initial_velocity[0].emplace("sin(12345.6 * x + 7891.2 * y)");
    s.initial_velocity[1].emplace("cos(9876.5 * x - 4321.1 * y)");
    s.boundary_conditions.push_back(test::condition("left", dynamics::BoundaryKind::fixed));
    return s;
  }
} // namespace

TEST(StableTimeStep, NinetyPercentOfTheBoundStaysBoundedFor1e5Steps)
{
  const auto model = stiff_plate();
  const double bound = model::stable_time_step(model);
  dynamics::ExplicitSolver solver(model, settings(0.9 * bound));
  solver.step(true);
  const double e0 = solver.measurements().kinetic;
  double       e_max = 0;
  for (int k = 1; k < 100000; ++k)
    {
      const bool measure = k % 1000 == 0;
      solver.step(measure);
      if (measure)
        {
          const auto &m = solver.measurements();
          e_max = std::max(e_max, m.kinetic + m.bulk_elastic + m.interface_elastic);
        }
    }
  test::report("dt = 0.9 x bound (%.4e s), 1e5 steps: max energy / initial = %.6f", 0.9 * bound,
                  e_max / e0);
  // Linear and stable: the discrete energy stays within O((omega dt)^2) of its start.
  EXPECT_LT(e_max / e0, 2.0);
  EXPECT_TRUE(std::isfinite(e_max));
}

TEST(StableTimeStep, AStepAboveTheBoundIsRefusedWithTheBound)
{
  const auto   model = stiff_plate();
  const double bound = model::stable_time_step(model);
  try
    {
      dynamics::ExplicitSolver solver(model, settings(1.5 * bound));
      FAIL() << "a time step of 1.5 x the bound was accepted";
    }
  catch (const std::invalid_argument &e)
    {
      const std::string what = e.what();
      EXPECT_NE(what.find("exceeds the stable bound"), std::string::npos) << what;
      // "use at most X s": X is the bound to 6 digits, rounded down, so that the
      // printed value is accepted when typed back (issue 8).
      const auto at = what.find("use at most ");
      ASSERT_NE(at, std::string::npos) << what;
      const double printed = std::strtod(what.c_str() + at + 12, nullptr);
      EXPECT_LE(printed, bound) << what;
      EXPECT_GT(printed, bound * (1 - 1e-5)) << what;
      EXPECT_NO_THROW(dynamics::ExplicitSolver(model, settings(printed))) << what;
    }
}

TEST(StableTimeStep, BoundIsNotFarBelowTheTrueLimit)
{
  // Above the true limit 2/omega_max the energy grows exponentially. Find the
  // first multiple of the bound where it does: that is how conservative it is.
  const auto   model = stiff_plate();
  const double bound = model::stable_time_step(model);
  double       unstable_at = 0;
  for (double f = 1.0; f < 4.0 && unstable_at == 0; f *= 1.1)
    {
      auto s            = settings(f * bound);
      s.force_time_step = true;
      dynamics::ExplicitSolver solver(model, std::move(s));
      solver.step(true);
      const double e0 = solver.measurements().kinetic;
      double       e  = e0;
      for (int k = 1; k < 3000 && e < 1e6 * e0; ++k)
        {
          solver.step(k % 100 == 0);
          if (k % 100 == 0)
            e = solver.measurements().kinetic + solver.measurements().bulk_elastic +
                solver.measurements().interface_elastic;
        }
      if (!(e < 100 * e0))
        unstable_at = f;
    }
  test::report("Gershgorin bound vs observed instability: unstable at %.2f x the bound",
                  unstable_at);
  // The bound must be safe (unstable only above it) and not wasteful (a factor < 3).
  EXPECT_GT(unstable_at, 1.0);
  EXPECT_LT(unstable_at, 3.0);
}
