// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// Where the kinetic energy of a state is: what the energy watchdog measures and
// names when a run creates energy (app/main.cc), so that the message points at the
// place and the interface law involved rather than at a guess.
#pragma once

#include <cfm/dynamics/explicit_solver.h>
#include <cfm/model/model.h>

#include <cstdint>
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

  /// Where a state holds non-finite values (NaN, infinity) when the energies
  /// turn non-finite: the nodes whose displacement or velocity is, and the
  /// interface points whose history is. Measured at a sample, a few steps after
  /// the first bad value, which by then has spread a cell per step: their
  /// bounding box holds where it began, and `first` is the node of lowest mesh
  /// vertex number among them (a name to find it by in the frames).
  struct NonFiniteSpot
  {
    std::size_t nodes = 0, points = 0; ///< non-finite nodes and interface points
    double      box[4] = {0, 0, 0, 0}; ///< x0, y0, x1, y1 of the nodes' reference positions [m]
    std::uint64_t first_vertex = 0;    ///< mesh vertex of the first bad node
    double      first[2] = {0, 0};     ///< its reference position [m]
    std::string quantity;              ///< "velocity", "displacement"
    std::string interfaces;            ///< the bad points' interface materials
    /// "412 nodes (displacement of mesh vertex 1234 at (x, y) m first) within ...".
    std::string describe() const;
  };
  /// Collective on a per-rank model (every rank's owned nodes and points).
  NonFiniteSpot locate_non_finite(const model::Model &m, const ExplicitSolver &solver);
} // namespace cfm::dynamics
