// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// The explicit step's check of a rate-dependent law (include/cfm/laws/rate_step_check.h).
#include <cfm/laws/rate_step_check.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace cfm::laws
{
  namespace
  {
    struct Drive
    {
      double peak = 0, energy = 0, time = 0;
      bool   failed = false;
    };

    /// One point opened by two faces of mass mu [kg/m^2] on springs k [Pa/m] whose far
    /// ends separate at speed v, central differences at dt, until the point fails or
    /// the time reaches t_end.
    Drive drive(const Law &law, const double mu, const double k, const double v,
                const double ramp, const double dt, const double t_end)
    {
      PointHistory h = law.initial(false);
      Drive        d;
      double       u = 0, w = 0;
      const auto   steps = std::size_t(std::ceil(t_end / dt - 1e-9));
      // The drive's speed rises smoothly, (1 - cos)/2 over ramp: an abrupt start would
      // set the faces ringing at their own frequency, and a rate law responds to that
      // ringing, which a coarse step resolves differently from a fine one: what is
      // compared would be the resolution of the ringing, not the law's stability.
      const double pi = 3.141592653589793;
      auto far_end    = [&](const double t) {
        return t >= ramp ? 0.5 * v * (t - 0.5 * ramp) :
                           0.25 * v * (t - ramp / pi * std::sin(pi * t / ramp));
      };
      for (std::size_t n = 0; n < steps; ++n)
        {
          const double t = n * dt;
          const double T = law.evaluate(2 * u, 0.0, dt, h).normal;
          d.peak         = std::max(d.peak, T);
          w += dt * (k * (far_end(t) - u) - T) / mu;
          u += dt * w;
          d.time = t + dt;
          if (h.broken)
            {
              d.failed = true;
              break;
            }
        }
      d.energy = h.dissipated;
      return d;
    }
  } // namespace

  RateStepCase RateStepCheck::worst() const
  {
    RateStepCase w{};
    for (const auto &c : cases)
      if (c.difference >= w.difference)
        w = c;
    return w;
  }

  std::string RateStepCheck::describe() const
  {
    const RateStepCase w = worst();
    char               buf[256];
    std::snprintf(buf, sizeof buf,
                  "one point opened at %.3g m/s peaks at %.4g MPa and dissipates %.4g J/m^2 at "
                  "the run's step, %.4g MPa and %.4g J/m^2 at a %u x smaller one (%.1f %% apart)",
                  w.speed, w.peak_step / 1e6, w.energy_step, w.peak_fine / 1e6, w.energy_fine,
                  refinement, 100 * w.difference);
    return buf;
  }

  RateStepCheck check_rate_step(const Law &law, const RateCheckNode &node, const double dt,
                                const double tolerance, const unsigned refinement,
                                const bool first_failure)
  {
    RateStepCheck check;
    check.rate_time  = law.rate_time();
    check.refinement = refinement;
    const CohesiveProperties p = law.properties();
    const double elastic = p.tensile_strength / law.max_stiffness(); // opening at the strength
    const double mu = node.mass_per_area, k = node.stiffness_per_area;
    // Ten periods of the faces' own ringing, sqrt(mu / (k + 2 k_max)) per radian.
    const double ramp =
      20 * 3.141592653589793 * std::sqrt(mu / (k + 2 * law.max_stiffness()));
    // Far enough for the slowest drive to fail: delta_ut (or 2 G_f/t_c) times the
    // largest multiplier a rate law may reach, capped at 2e5 of the run's steps.
    const double reach =
      std::max(p.ultimate_opening, 2 * law.fracture_energy() / p.tensile_strength);
    for (const double n : {2.0, 20.0, 200.0, 2000.0})
      {
        const double v     = elastic / (n * dt);
        const double t_end = std::min(200.0 * reach / v, 2e5 * dt);
        const Drive  s     = drive(law, mu, k, v, ramp, dt, t_end);
        const Drive  f     = drive(law, mu, k, v, ramp, dt / refinement, s.time);
        RateStepCase c{v, s.peak, f.peak, s.energy, f.energy, 0};
        c.difference = std::abs(s.peak - f.peak) / std::max(f.peak, 1e-300);
        if (f.energy > 0)
          c.difference = std::max(c.difference, std::abs(s.energy - f.energy) / f.energy);
        check.cases.push_back(c);
        check.passed = check.passed && c.difference <= tolerance;
        // The drives run fastest first: the slowest costs the most steps.
        if (first_failure && !check.passed)
          break;
      }
    return check;
  }

  std::shared_ptr<const Law> choose_rate_time(const Law &law, const RateCheckNode &node,
                                              const double dt, std::vector<RateStepCheck> *tried)
  {
    for (int k = -1; k <= 10; ++k)
      {
        const double tau = k < 0 ? 0.0 : dt * std::ldexp(1.0, k);
        auto         candidate = law.with_rate_time(tau);
        if (!candidate)
          return nullptr;
        RateStepCheck c = check_rate_step(*candidate, node, dt, 0.05, 16, true);
        const bool    ok = c.passed;
        if (tried)
          tried->push_back(std::move(c));
        if (ok)
          return candidate;
      }
    return nullptr;
  }
} // namespace cfm::laws
