// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// Where the kinetic energy of a state is: what the energy watchdog measures and
// names when a run creates energy (app/main.cc), so that the message points at the
// place and the interface law involved rather than at a guess.
#pragma once

#include <cfm/dynamics/explicit_solver.h>
#include <cfm/model/model.h>

#include <string>

namespace cfm::dynamics
{
  struct KineticHotSpot
  {
    std::size_t node = 0;
    double      speed = 0;          ///< of the fastest node [m/s]
    double      x = 0, y = 0;       ///< its current position [m]
    double      total = 0;          ///< the kinetic energy [J]
    double      share = 0;          ///< of it within `radius` of the node
    std::size_t points = 0, failed = 0; ///< interface points on the node, failed of them
    std::string interfaces;         ///< "upper-upper (RD-F), ..."
    /// "the fastest node (...) is at (...), and 93 % of the kinetic energy ...".
    std::string describe() const;
  };

  /// The state's fastest node and the share of the kinetic energy within radius of it
  /// (the state as the solver holds it: call gather_state first on a replicated
  /// model on several ranks). On a per-rank model on several ranks: over every
  /// rank's owned nodes, collective.
  KineticHotSpot locate_kinetic_energy(const model::Model &m, const ExplicitSolver &solver,
                                       double radius);
} // namespace cfm::dynamics
