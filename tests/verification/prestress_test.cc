// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// Pre-stressed starts (dynamics/prestress.h, issue 10 item 3): the implicit static
// state and the thesis's damped relaxation solve the same held problem, so their
// stress fields agree to the relaxation's tolerance; a run started from either
// has a closed energy balance from t = 0 and stays at rest where nothing breaks.
#include "../support/run_helpers.h"
#include "../support/test_meshes.h"

#include <cfm/dynamics/prestress.h>

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>

using namespace cfm;

namespace
{
  /// A 32 x 16 mm PMMA strip of two elastic halves joined by an interface on the
  /// centre line, its top edge pulled up by a displacement that grows along x, the
  /// bottom fixed: a non-uniform state through the interface.
  struct Strip
  {
    model::Model             model;
    dynamics::SolverSettings settings;

    explicit Strip(const dynamics::Kinematics kinematics)
    {
      const auto mesh = test::rectangle(32, 16, 0.032, 0.016, false, [](double, double y) {
        return y < 0.008 ? std::string("lower") : std::string("upper");
      });
      model::ModelSpec spec;
      spec.thickness = 1e-3;
      spec.regions   = {test::region("upper", model::RegionType::elastic, 3.09e9, 0.35, 1180),
                        test::region("lower", model::RegionType::elastic, 3.09e9, 0.35, 1180)};
      spec.interface_materials = {
        {"upper", "lower", test::cfm_law(5.83e14, 2.89e14, 75e6, 75e6, 0, 288)}};
      model = model::build_model(mesh, spec);
      settings.kinematics = kinematics;
      settings.end_time   = 1e-6;
      settings.boundary_conditions.push_back(test::condition("bottom", dynamics::BoundaryKind::fixed));
      settings.boundary_conditions.push_back(
        test::condition("top", dynamics::BoundaryKind::displacement, "", "2e-6 * (1 + x / 0.032)"));
    }

    std::vector<double> stress(const std::vector<double> &u) const
    {
      auto s                 = settings;
      s.initial_displacement = u;
      dynamics::ExplicitSolver solver(model, std::move(s));
      std::vector<double> strain, stress;
      solver.cell_fields(strain, stress);
      return stress;
    }
  };

  double relative_difference(const std::vector<double> &a, const std::vector<double> &b)
  {
    double diff = 0, size = 0;
    for (std::size_t i = 0; i < a.size(); ++i)
      diff = std::max(diff, std::abs(a[i] - b[i])), size = std::max(size, std::abs(b[i]));
    return diff / size;
  }
} // namespace

TEST(Prestress, StaticAndDampedRelaxationGiveTheSameStressField)
{
  // Small-strain kinematics: the static solve is linear, and so must be the
  // relaxation for the two to agree beyond O(strain) = 1e-4 (corotational CSTs
  // are geometrically exact).
  Strip strip(dynamics::Kinematics::small_strain);
  const auto implicit = dynamics::static_initial_state(strip.model, strip.settings);
  dynamics::RelaxationSettings relaxation;
  relaxation.tolerance = 1e-10;
  const auto relaxed   = dynamics::relaxed_initial_state(strip.model, strip.settings, relaxation);
  const double du = relative_difference(relaxed.displacement, implicit.displacement);
  const double ds = relative_difference(strip.stress(relaxed.displacement),
                                        strip.stress(implicit.displacement));
  test::report("static: %.3f s, stored %.6e J, residual %.1e; damped relaxation: %.3f s, %zu "
               "steps, stored %.6e J, ratio %.1e, kinetic energy dropped %.1e J; "
               "displacement differs by %.2e, stress by %.2e (relative to the largest)",
               implicit.seconds, implicit.bulk_energy + implicit.interface_energy,
               implicit.residual, relaxed.seconds, relaxed.steps,
               relaxed.bulk_energy + relaxed.interface_energy, relaxed.residual,
               relaxed.residual_kinetic, du, ds);
  EXPECT_TRUE(relaxed.converged);
  EXPECT_LT(implicit.residual, 1e-10);
  // The bound: the stress fields within 1e-6 of each other.
  EXPECT_LT(ds, 1e-6);
  EXPECT_LT(du, 1e-6);
  EXPECT_NEAR(relaxed.bulk_energy + relaxed.interface_energy,
              implicit.bulk_energy + implicit.interface_energy,
              1e-6 * (implicit.bulk_energy + implicit.interface_energy));
  EXPECT_GT(implicit.interface_energy, 0.0);
}

TEST(Prestress, ARunFromTheStaticStateStaysThereWithItsEnergy)
{
  // Nothing breaks at this load: the centre line carries ~0.6 MPa (1 % of t_c),
  // where the law's secant k_t exp(-delta/delta_ct) is within 0.3 % of the held
  // springs' k_t. The run released from the held state starts near equilibrium
  // and its books count the state's energy at t = 0: the balance closes and the
  // kinetic energy is what the slightly softer secant releases (measured 3.6e-7 of
  // the stored energy; bound 1 %).
  Strip strip(dynamics::Kinematics::corotational);
  const auto initial = dynamics::static_initial_state(strip.model, strip.settings);
  auto       s       = strip.settings;
  s.initial_displacement = initial.displacement;
  dynamics::ExplicitSolver solver(strip.model, std::move(s));
  const auto   steps = std::size_t(20e-6 / solver.time_step());
  double       largest_kinetic = 0, worst_error = 0;
  for (std::size_t k = 0; k < steps; ++k)
    {
      solver.step(k % 20 == 0);
      if (k % 20 == 0)
        {
          largest_kinetic = std::max(largest_kinetic, solver.measurements().kinetic);
          worst_error     = std::max(worst_error, solver.measurements().energy_error);
        }
    }
  const double stored = initial.bulk_energy + initial.interface_energy;
  test::report("held state %.6e J; over 20 us: largest kinetic energy %.2e J (%.2e of it), "
               "energy balance error %.1e", stored, largest_kinetic, largest_kinetic / stored,
               worst_error);
  EXPECT_NEAR(solver.measurements().initial_energy, stored, 0.01 * stored);
  EXPECT_LT(largest_kinetic, 0.01 * stored);
  EXPECT_LT(worst_error, 1e-3);
  EXPECT_EQ(solver.measurements().broken, 0u);
}
