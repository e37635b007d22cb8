// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// Pre-stressed starts (`subsection Initial state`): the state at t = 0 of a scene
// whose loads at t = 0 are not zero (a strip pre-strained by its held edges,
// thesis chapter 8), as the explicit run's initial displacement. The problem is
// the elastic one with every intact interface held intact (linear springs k_t,
// k_s; pre-cracked points carry nothing), solved either
//  - implicitly (`Type = static`): one sparse Cholesky solve, or
//  - by damped explicit relaxation (`Type = damped relaxation`, what the thesis
//    did): local damping with the loads held at t = 0 until the unbalanced-force
//    ratio falls below a tolerance; the velocities are then dropped.
// Both report what a comparison needs: wall time, stored energy, residual
// kinetic energy at release.
#pragma once

#include <cfm/dynamics/explicit_solver.h>
#include <cfm/dynamics/static_solver.h>
#include <cfm/model/model.h>

#include <string>
#include <vector>

namespace cfm::dynamics
{
  struct InitialState
  {
    std::string         method;       ///< "static" or "damped relaxation"
    std::vector<double> displacement; ///< 2 per node [m]
    double      seconds          = 0; ///< wall time of the solve or the relaxation
    double      bulk_energy      = 0; ///< strain energy of the held state [J]
    double      interface_energy = 0; ///< in the held interface springs [J]
    double      residual_kinetic = 0; ///< kinetic energy dropped at release [J] (static: 0)
    /// Static: |K u - f| / |f|. Relaxation: its last unbalanced-force ratio.
    double      residual = 0;
    std::size_t steps    = 0; ///< relaxation steps (static: 0)
    bool        converged = true;
    std::string note; ///< static: rigid motions no constraint stops, pinned (else empty)
    std::string linear_solver; ///< static: StaticOptions::method that ran
    unsigned    iterations = 0; ///< static: its iterations (0: a direct solver)
  };

  /// The model with every interface law replaced by linear springs (k_t, k_s of
  /// its properties) that never break: the held problem.
  model::Model held_model(const model::Model &model);

  /// `settings` are the scene's (boundary conditions, loads at t = 0). On a
  /// per-rank model on several ranks the solve is distributed (Trilinos;
  /// `options.method` "cholmod" becomes "amesos-mumps"), collective.
  InitialState static_initial_state(const model::Model &model, const SolverSettings &settings,
                                    const StaticOptions &options = {});

  struct RelaxationSettings
  {
    double      tolerance = 1e-6; ///< unbalanced-force ratio that ends it
    double      damping   = 0.8;  ///< Cundall's local damping alpha (Eq 4-23)
    std::size_t max_steps = 2000000;
    std::size_t check_interval = 50; ///< steps between two measurements of the ratio
  };
  InitialState relaxed_initial_state(const model::Model &model, const SolverSettings &settings,
                                     const RelaxationSettings &relaxation);
} // namespace cfm::dynamics
