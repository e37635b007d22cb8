// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// Verification (b): undamped free vibration of a breakable strip through the CFM
// law's reversible hardening branch. No load does work and nothing dissipates, so
// kinetic + bulk elastic + interface elastic energy must stay constant.
#include "../support/run_helpers.h"
#include "../support/test_meshes.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace cfm;

namespace
{
  struct Drift
  {
    double drift, max_deviation, balance_error;
  };

  Drift vibrate(const double shear_to_normal_stiffness, const bool orthotropic,
                const bool potential = false, const double cohesion_to_strength = 1.0)
  {
    constexpr double E = 25.8e9, rho = 2650, L = 1.0, H = 0.1;
    const unsigned   nx = 40, ny = 4;
    const double     h  = L / nx;
    const auto       mesh = test::rectangle(nx, ny, L, H);
    model::ModelSpec spec;
    spec.regions = {test::region("body", model::RegionType::breakable, E, 0.25, rho)};
    const double k_t = 100 * E / h, t_c = 10e6;
    // c_c = t_c: with k_s = k_t the tension and compression-shear branches of an
    // intact point meet at delta_n = 0 (doc/model-notes.md).
    const auto law = test::cfm_law(k_t, shear_to_normal_stiffness * k_t, t_c,
                                   cohesion_to_strength * t_c, 30, 100,
                                   {{"Open shear stiffness", orthotropic ? "k_s" : "k_t"},
                                    {"Mixed mode", potential ? "potential" : "thesis"}});
    spec.interface_materials = {{"body", "body", law}};
    const auto model = model::build_model(mesh, spec);

    dynamics::SolverSettings s;
    s.end_time = 1; // not used: we step by hand
    // Axial first mode between fixed ends; amplitude keeps openings below delta_ct/3.
    s.initial_velocity[0].emplace("0.2 * sin(pi * x)");
    s.boundary_conditions.push_back(test::condition("left", dynamics::BoundaryKind::fixed));
    s.boundary_conditions.push_back(test::condition("right", dynamics::BoundaryKind::fixed));
    dynamics::ExplicitSolver solver(model, std::move(s));

    const int           steps = 10000;
    std::vector<double> energy;
    double              balance = 0;
    for (int k = 0; k < steps; ++k)
      {
        const bool measure = k % 10 == 0;
        solver.step(measure);
        if (measure)
          {
            const auto &m = solver.measurements();
            energy.push_back(m.kinetic + m.bulk_elastic + m.interface_elastic);
            if (orthotropic || potential || shear_to_normal_stiffness == 1.0)
              {
                EXPECT_EQ(m.damaged + m.broken, 0u) << "the vibration must stay in hardening";
              }
            balance = std::max(balance, m.energy_error);
          }
      }
    // Drift: mean over the last tenth against the first tenth (the total of central
    // differences oscillates at O((omega dt)^2) within a period; drift is the trend).
    const std::size_t n = energy.size(), w = n / 10;
    double            first = 0, last = 0, dev = 0;
    for (std::size_t i = 0; i < w; ++i)
      first += energy[i] / w, last += energy[n - w + i] / w;
    for (const double e : energy)
      dev = std::max(dev, std::abs(e - energy[0]) / energy[0]);
    return {std::abs(last - first) / first, dev, balance};
  }
} // namespace

TEST(UndampedVibration, EnergyDoesNotDriftThroughTheReversibleLaw)
{
  // k_s = k_t (both open-shear options agree), and k_s = k_t/10 as Augig granite
  // with the energy-consistent open shear stiffness k_s.
  for (const double ratio : {1.0, 0.1})
    {
      const auto r = vibrate(ratio, ratio != 1.0);
      test::report("undamped vibration, k_s/k_t = %.2g%s, 1e4 steps: drift %.3e, max "
                   "deviation %.3e, balance error %.3e", ratio,
                   ratio != 1.0 ? " (open shear on k_s)" : "", r.drift, r.max_deviation,
                   r.balance_error);
      EXPECT_LT(r.drift, 1e-4); // the bound
      EXPECT_LT(r.balance_error, 1e-4);
    }
}

TEST(UndampedVibration, MixedModePotentialConservesEnergyForAnyStiffnessRatio)
{
  // 'Mixed mode = potential' with Augig granite's ratios (k_s = 0.1 k_t, c_c = 3.1
  // t_c), where the thesis's law gains energy (below): same bound as above.
  const auto r = vibrate(0.1, false, true, 3.1);
  test::report("undamped vibration, mixed-mode potential, k_s/k_t = 0.1, c_c/t_c = 3.1, "
               "1e4 steps: drift %.3e, max deviation %.3e, balance error %.3e",
               r.drift, r.max_deviation, r.balance_error);
  EXPECT_LT(r.drift, 1e-4);
  EXPECT_LT(r.balance_error, 1e-4);
}

TEST(UndampedVibration, ThesisOpenShearPumpsEnergyWhenShearStiffnessDiffers)
{
  // The letter of Eq 5-2/5-10 (shear on k_t when open, on k_s when closed): every
  // closure at non-zero slip creates energy. This documents the defect that
  // doc/model-notes.md describes; if it ever stops showing, revisit the note.
  const auto r = vibrate(0.1, false);
  test::report("undamped vibration, open shear on k_t, k_s/k_t = 0.1, 1e4 steps: energy "
               "grows to %.3g x its initial value", 1 + r.max_deviation);
  EXPECT_GT(r.max_deviation, 1.0);
}
