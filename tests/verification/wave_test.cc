// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// Verification (a): a longitudinal wave in a strip against d'Alembert's solution.
// With nu = 0 a strip carries exactly 1-D waves at c = sqrt(E/rho). The left end is
// driven with a smooth velocity ramp; before the wave reaches the far end
// u(x, t) = U(t - x/c), U(tau) = integral of the prescribed velocity.
#include "../support/run_helpers.h"
#include "../support/strip_wave.h"
#include "../support/test_meshes.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace cfm;

namespace
{
  using namespace test::strip_wave;

  struct WaveResult
  {
    double l2_error, arrival_error, h;
    double wall;
  };

  WaveResult run(const unsigned refinement, const bool breakable)
  {
    const unsigned nx = 40 * refinement, ny = 2 * refinement;
    const auto     mesh = test::rectangle(nx, ny, L, H);
    model::ModelSpec spec;
    spec.regions = {test::region("body", breakable ? model::RegionType::breakable :
                                                        model::RegionType::elastic,
                                    E, 0.0, rho)};
    const double h = L / nx;
    // Stiff interfaces, k h / E = 1e4: they slow the wave by ~ E/(2 k h) = 5e-5.
    spec.interface_materials = {{"body", "body", test::springs(1e4 * E / h, 1e4 * E / h)}};
    const auto model = model::build_model(mesh, spec);

    dynamics::SolverSettings s;
    s.end_time = 0.8 * L / c;
    s.boundary_conditions.push_back(test::condition(
      "left", dynamics::BoundaryKind::velocity,
      "0.1 * (t < " + std::to_string(tr) + " ? 0.5 * (1 - cos(pi * t / " + std::to_string(tr) +
        ")) : 1)"));
    dynamics::ExplicitSolver solver(model, std::move(s));

    // Probe: nodes at x = 0.6 L; arrival = time its mean u reaches U(tr)/2.
    const double x_probe = 0.6 * L;
    std::vector<unsigned> probe;
    for (unsigned n = 0; n < model.n_nodes; ++n)
      if (std::abs(model.reference_position[2 * n] - x_probe) < 1e-9)
        probe.push_back(n);
    const double target = 0.5 * U(tr);
    double       tau_half = 0; // U(tau_half) = target, by bisection
    {
      double a = 0, b = tr;
      for (int i = 0; i < 60; ++i)
        (U(0.5 * (a + b)) < target ? a : b) = 0.5 * (a + b);
      tau_half = 0.5 * (a + b);
    }
    const double expected_arrival = x_probe / c + tau_half;
    double       arrival = -1, previous_u = 0, previous_t = 0;
    const auto   n_steps = std::size_t(std::ceil(0.8 * L / c / solver.time_step()));
    for (std::size_t k = 0; k < n_steps; ++k)
      {
        solver.step(false);
        const double t = solver.time(); // u now holds u(t)
        double       mean = 0;
        for (const unsigned n : probe)
          mean += solver.displacement()[2 * n];
        mean /= probe.size();
        if (arrival < 0 && mean >= target)
          arrival = previous_t + (t - previous_t) * (target - previous_u) / (mean - previous_u);
        previous_u = mean, previous_t = t;
      }
    const double t = solver.time();
    double       num = 0, den = 0;
    for (unsigned n = 0; n < model.n_nodes; ++n)
      {
        const double exact = U(t - model.reference_position[2 * n] / c);
        const double d     = solver.displacement()[2 * n] - exact;
        num += model.mass[n] * d * d;
        den += model.mass[n] * exact * exact;
      }
    return {std::sqrt(num / den), std::abs(arrival - expected_arrival) / expected_arrival, h, 0};
  }
} // namespace

class WaveInStrip : public ::testing::TestWithParam<bool>
{};

TEST_P(WaveInStrip, MatchesDAlembertAndConvergesUnderRefinement)
{
  const bool breakable = GetParam();
  test::report("wave in a strip (%s): c = %.1f m/s, ramp %.3g s", breakable ?
                    "breakable, unbreakable interfaces k h/E = 1e4" : "elastic region",
                  c, tr);
  test::report("  %10s %14s %16s", "h [m]", "L2 error", "arrival error");
  std::vector<WaveResult> results;
  for (const unsigned r : {1u, 2u, 4u})
    {
      results.push_back(run(r, breakable));
      test::report("  %10.4g %14.4e %16.4e", results.back().h, results.back().l2_error,
                      results.back().arrival_error);
    }
  for (const auto &r : results) // issue's bound: the front arrives within 1 %
    EXPECT_LT(r.arrival_error, 0.01);
  // Dispersion error of central differences + CST falls with h (second order for a
  // smooth pulse): demand a strict decrease and at least a factor 2 per halving.
  for (std::size_t i = 1; i < results.size(); ++i)
    EXPECT_LT(results[i].l2_error, 0.5 * results[i - 1].l2_error);
  test::report("  observed order %.2f", std::log2(results[1].l2_error / results[2].l2_error));
}

INSTANTIATE_TEST_SUITE_P(Regions, WaveInStrip, ::testing::Values(false, true),
                         [](const auto &info) { return info.param ? "Breakable" : "Elastic"; });
