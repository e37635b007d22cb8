// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// Verification: the energy monitor watches from the first step (issue 8). A run
// whose time step is 1.5x the stable bound blows up within a few hundred steps; the
// monitor must say so then, however long the run was meant to be, name the term
// that grew, and never report a largest error of 0 for a run that went to NaN. A
// sound run must not be flagged in its first steps, when every energy is
// round-off or the first increment of a ramp.
#include "../support/run_helpers.h"
#include "../support/test_meshes.h"

#include <cfm/dynamics/energy_locator.h>
#include <cfm/dynamics/energy_monitor.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

using namespace cfm;

namespace
{
  struct Outcome
  {
    dynamics::EnergyMonitor::Verdict verdict = dynamics::EnergyMonitor::Verdict::ok;
    std::size_t                      step    = 0;
    double                           first_error = 0, floor = 0, largest = 0;
    std::string                      message;
  };

  /// A 50 x 25 mm breakable plate of 400 cells, granite-like.
  model::Model plate()
  {
    constexpr double E = 25.8e9, L = 0.05;
    const auto       mesh = test::rectangle(20, 10, L, L / 2);
    model::ModelSpec spec;
    spec.regions = {test::region("body", model::RegionType::breakable, E, 0.23, 2650)};
    spec.interface_materials = {{"body", "body", test::cfm_law(100 * E / (L / 20), 100 * E / (L / 20),
                                                               12e6, 12e6, 30, 20)}};
    spec.thickness = 0.01;
    return model::build_model(mesh, spec);
  }

  Outcome watch(const double step_over_bound, const std::size_t steps)
  {
    const auto model = plate();
    auto settings = [] {
      dynamics::SolverSettings s;
      s.end_time = 10e-3; // meant to run 10 ms
      s.boundary_conditions.push_back(test::condition("bottom", dynamics::BoundaryKind::fixed));
      s.boundary_conditions.push_back(test::condition(
        "top", dynamics::BoundaryKind::displacement, "",
        "1e-6 * (t < 20e-6 ? 0.5 * (1 - cos(pi * t / 20e-6)) : 1)"));
      return s;
    };
    auto s = settings();
    if (step_over_bound > 0)
      {
        s.time_step       = step_over_bound * dynamics::ExplicitSolver(model, settings()).stable_time_step();
        s.force_time_step = true;
      }
    dynamics::ExplicitSolver solver(model, std::move(s));
    dynamics::EnergyMonitor  monitor;
    Outcome                  o;
    o.floor = solver.energy_floor();
    for (std::size_t n = 0; n < steps; ++n)
      {
        solver.step(true);
        const auto &m = solver.measurements();
        if (n == 1)
          o.first_error = m.energy_error;
        o.verdict = monitor.update(m);
        o.step    = n;
        if (o.verdict == dynamics::EnergyMonitor::Verdict::stop ||
            o.verdict == dynamics::EnergyMonitor::Verdict::non_finite)
          break;
      }
    o.largest = monitor.largest_error();
    o.message = monitor.message();
    return o;
  }
} // namespace

TEST(EnergyMonitor, CatchesABlowUpAtOnceInALongRun)
{
  const auto o = watch(1.5, 20000);
  test::report("dt = 1.5 x bound: verdict %d at step %zu, largest error %g: %s", int(o.verdict),
               o.step, o.largest, o.message.c_str());
  using V = dynamics::EnergyMonitor::Verdict;
  ASSERT_TRUE(o.verdict == V::stop || o.verdict == V::non_finite);
  // Unstable modes double every few steps from round-off: well within 2000 steps
  // (a few us of a 10 ms run; the old monitor ignored the first 5 % = 0.5 ms).
  EXPECT_LT(o.step, 2000u);
  EXPECT_TRUE(std::isnan(o.largest) || o.largest > 0.5) << "never 0 for a run that blew up";
  EXPECT_NE(o.message.find("energy"), std::string::npos) << "names the term that grew";
}

TEST(EnergyMonitor, ASoundRunIsNotFlaggedFromItsFirstStep)
{
  const auto o = watch(0, 3000);
  test::report("sound run: floor %.3g J, error at step 1 %.3g, largest over 3000 steps %.3g",
               o.floor, o.first_error, o.largest);
  // The floor: 1e-3 of E (u/L)^2 V/2 with u = 1 um, L = sqrt(area) = 0.035 m.
  const double E = 25.8e9, V = 0.05 * 0.025 * 0.01, u = 1e-6, L = std::sqrt(0.05 * 0.025);
  EXPECT_NEAR(o.floor, 1e-3 * 0.5 * E * (u / L) * (u / L) * V, 1e-12 * o.floor);
  EXPECT_EQ(int(o.verdict), int(dynamics::EnergyMonitor::Verdict::ok));
  // A smooth ramp: the start-up error relative to the floor is tiny; the largest
  // error of the sound run stays below the 1 % the held tests demand.
  EXPECT_LT(o.largest, 0.01);
}

// Where a run that went non-finite holds its bad values (the message of the stop,
// dynamics::locate_non_finite): NaN put into two nodes' state through a checkpoint
// (the solver's own load path) must be found at exactly those nodes, the first
// being the one of lower mesh vertex index, and nothing else reported.
TEST(EnergyMonitor, NamesTheNodesThatHoldNonFiniteValues)
{
  const auto               model = plate();
  dynamics::SolverSettings s;
  s.end_time = 1e-3;
  s.boundary_conditions.push_back(test::condition("bottom", dynamics::BoundaryKind::fixed));
  s.boundary_conditions.push_back(test::condition("top", dynamics::BoundaryKind::displacement, "", "1e-3 * t"));
  dynamics::ExplicitSolver solver(model, std::move(s));
  for (int n = 0; n < 50; ++n)
    solver.step(false);
  EXPECT_EQ(dynamics::locate_non_finite(model, solver).nodes, 0u) << "a sound state";

  io::StateArchive saved(io::StateArchive::Mode::save);
  solver.checkpoint(saved);
  // Two nodes far apart: u of the one of the higher vertex index, v of the other.
  std::size_t a = 0, b = 0;
  for (std::size_t n = 0; n < model.n_nodes; ++n)
    {
      if (model.node_vertex[n] < model.node_vertex[a])
        a = n;
      if (model.node_vertex[n] > model.node_vertex[b])
        b = n;
    }
  auto poison = [&](const char *item, const std::size_t node) {
    auto &data = saved.items().at(std::string("solver/") + item).data;
    const double nan = std::nan("");
    std::memcpy(data.data() + 2 * node * sizeof(double) + sizeof(double), &nan, sizeof nan);
  };
  poison("u", b);
  poison("v", a);
  io::StateArchive loading(saved.items());
  solver.checkpoint(loading);
  const auto spot = dynamics::locate_non_finite(model, solver);
  test::report("%s", spot.describe().c_str());
  EXPECT_EQ(spot.nodes, 2u);
  EXPECT_EQ(spot.points, 0u);
  EXPECT_EQ(spot.first_vertex, model.node_vertex[a]);
  EXPECT_EQ(spot.quantity, "velocity");
  EXPECT_EQ(spot.first[0], model.reference_position[2 * a]);
  EXPECT_EQ(spot.first[1], model.reference_position[2 * a + 1]);
  const double xa = model.reference_position[2 * a], xb = model.reference_position[2 * b];
  const double ya = model.reference_position[2 * a + 1], yb = model.reference_position[2 * b + 1];
  EXPECT_EQ(spot.box[0], std::min(xa, xb));
  EXPECT_EQ(spot.box[2], std::max(xa, xb));
  EXPECT_EQ(spot.box[1], std::min(ya, yb));
  EXPECT_EQ(spot.box[3], std::max(ya, yb));
  EXPECT_NE(spot.describe().find("2 nodes hold non-finite values"), std::string::npos);
}
