// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// Implicit linear static solve K u = f on the model's initial state: bulk CSTs and
// every intact interface point as springs k_t (normal) and k_s (shear); broken
// points carry nothing. For static linear problems (R1, patch tests) and for
// pre-stressed starts of dynamic runs, where thousands of damped explicit steps
// would be needed with k_t h/E ~ 1e3.
#pragma once

#include <cfm/model/model.h>

#include <string>
#include <utility>
#include <vector>

namespace cfm::dynamics
{
  struct StaticSolution
  {
    std::vector<double> displacement; ///< 2 per node [m]
    std::size_t         free_dofs = 0;
    std::size_t         nonzeros  = 0; ///< of the whole matrix, both triangles
    double              residual  = 0; ///< |K u - f| / |f| on the free dofs
    double              seconds   = 0;
    std::string         note;          ///< rigid motions left free and pinned (else empty)
    std::string         method;        ///< the linear solver that ran (StaticOptions)
    unsigned            iterations = 0;///< its iterations (0 for a direct solver)
  };

  /// The linear solver of the static solve: "cholmod" (supernodal Cholesky, the
  /// default), "cg-ml" (Trilinos CG with ML's AMG, to `tolerance` relative
  /// residual), "amesos-klu" (Trilinos's direct KLU, serial) or "amesos-mumps"
  /// (MUMPS's distributed direct LU through Trilinos); doc/performance.md
  /// "Static solve".
  struct StaticOptions
  {
    std::string method    = "cholmod";
    double      tolerance = 1e-10;
  };

  /// `load` holds 2 nodal forces per node [N]; `constraints` (dof, value [m]).
  /// A rigid motion of a body that no constraint stops is pinned at one node when
  /// the loads do no work on it (note says so); throws std::runtime_error when they
  /// do, or when the reduced stiffness is singular otherwise (a mechanism).
  StaticSolution solve_linear_static(const model::Model                          &model,
                                     const std::vector<double>                   &load,
                                     const std::vector<std::pair<unsigned, double>> &constraints,
                                     const StaticOptions &options = {});

  /// Nodal forces of a uniform traction (tx, ty) [Pa] on a named boundary's edges.
  void add_boundary_traction(const model::Model &model, const std::string &boundary,
                             double tx, double ty, std::vector<double> &load);
} // namespace cfm::dynamics
