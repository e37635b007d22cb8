// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
#include <cfm/dynamics/prestress.h>
#include <cfm/dynamics/static_solver.h>
#include <cfm/laws/law.h>

#include <chrono>
#include <stdexcept>

namespace cfm::dynamics
{
  namespace
  {
    double seconds_since(const std::chrono::steady_clock::time_point start)
    {
      return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    }

    /// The scene's settings for a run of the held problem: no contact, no staged
    /// loading, no output-time limits.
    SolverSettings held_settings(const SolverSettings &scene)
    {
      SolverSettings s = scene;
      s.contact                 = false;
      s.staged                  = {};
      s.initial_displacement    = {};
      s.hold_loads              = true;
      return s;
    }

    /// Strain energies of a displacement of the held model: one measured step of
    /// a solver that starts there (its measurements are of the state at the
    /// step's start).
    void measure_energies(const model::Model &held, const SolverSettings &scene,
                          const std::vector<double> &u, InitialState &out)
    {
      SolverSettings s       = held_settings(scene);
      s.initial_displacement = u;
      s.initial_velocity     = {};
      ExplicitSolver probe(held, std::move(s));
      probe.step(true);
      out.bulk_energy      = probe.measurements().bulk_elastic;
      out.interface_energy = probe.measurements().interface_elastic;
    }
  } // namespace

  model::Model held_model(const model::Model &model)
  {
    model::Model held = model;
    for (auto &law : held.laws)
      law = laws::make_law("elastic", law->properties());
    return held;
  }

  InitialState static_initial_state(const model::Model &model, const SolverSettings &settings,
                                    const StaticOptions &options)
  {
    const auto   start = std::chrono::steady_clock::now();
    InitialState out;
    out.method = "static";
    const model::Model held = held_model(model);
    std::vector<double>                      load;
    std::vector<std::pair<unsigned, double>> prescribed;
    {
      ExplicitSolver setup(held, held_settings(settings));
      setup.loads_at_start(load, prescribed);
    }
    const StaticSolution solution = solve_linear_static(held, load, prescribed, options);
    out.displacement = solution.displacement;
    out.residual     = solution.residual;
    out.note         = solution.note;
    out.linear_solver = solution.method;
    out.iterations    = solution.iterations;
    out.seconds      = seconds_since(start);
    measure_energies(held, settings, out.displacement, out);
    return out;
  }

  InitialState relaxed_initial_state(const model::Model &model, const SolverSettings &settings,
                                     const RelaxationSettings &relaxation)
  {
    const auto   start = std::chrono::steady_clock::now();
    InitialState out;
    out.method = "damped relaxation";
    const model::Model held = held_model(model);
    SolverSettings     s    = held_settings(settings);
    s.local_damping         = relaxation.damping;
    s.initial_velocity      = {};
    ExplicitSolver solver(held, std::move(s));
    double ratio = 1;
    while (out.steps < relaxation.max_steps)
      {
        const bool check = (out.steps + 1) % relaxation.check_interval == 0;
        solver.step(check);
        ++out.steps;
        if (check)
          {
            ratio = solver.measurements().unbalanced_force_ratio;
            out.residual_kinetic = solver.measurements().kinetic;
            if (ratio <= relaxation.tolerance)
              break;
          }
      }
    solver.gather_state();
    out.residual     = ratio;
    out.converged    = ratio <= relaxation.tolerance;
    out.displacement = solver.displacement();
    out.seconds      = seconds_since(start);
    measure_energies(held, settings, out.displacement, out);
    return out;
  }
} // namespace cfm::dynamics
