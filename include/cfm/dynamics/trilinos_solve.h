// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// The static solve's linear system through Trilinos (issue 11 item 6), beside
// CHOLMOD: CG preconditioned by ML's smoothed-aggregation AMG, or Amesos's KLU
// direct solver. On one rank for now (MPI_COMM_SELF); the distributed model will
// hand each rank its rows. No deal.II or Trilinos type in this header.
#pragma once

#include <mpi.h>

#include <string>
#include <vector>

namespace cfm::dynamics
{
  struct TrilinosReport
  {
    unsigned iterations    = 0; ///< CG iterations (0 for the direct solver)
    double   setup_seconds = 0; ///< matrix copy and preconditioner / factorisation
    double   solve_seconds = 0;
    unsigned long long nonzeros = 0; ///< of the assembled matrix (distributed: over the ranks)
  };

  /// Solves K x = b for symmetric positive definite K given by its lower triangle
  /// in compressed-column form (Eigen's default: column j's entries are
  /// rows[start[j] .. start[j+1]), all >= j). method: "cg-ml" (relative residual
  /// `tolerance`; dofs interleaved x, y give ML the two translations as near-null
  /// space), "amesos-klu" or "amesos-mumps". Throws std::runtime_error if the
  /// solve fails.
  std::vector<double> trilinos_solve(int n, const int *start, const int *rows, const double *values,
                                     const std::vector<double> &b, const std::string &method,
                                     double tolerance, TrilinosReport &report);

  /// The distributed system of a per-rank model (collective over comm): this rank
  /// owns the global rows [first_row, first_row + owned_rows) of `global_rows`, and
  /// adds entries (rows[k], columns[k], values[k]) anywhere, also to rows another
  /// rank owns (a cell's stiffness on a neighbour's node); entries of the same
  /// place add up. K must be symmetric positive definite with rows interleaved
  /// (x, y) from an even first row. b: the owned rows' right-hand side. Returns
  /// the owned rows' solution; `residual` |K x - b| / |b| over all rows.
  std::vector<double> trilinos_solve_distributed(MPI_Comm comm, unsigned long long first_row,
                                                 unsigned long long owned_rows,
                                                 unsigned long long global_rows,
                                                 const std::vector<unsigned long long> &rows,
                                                 const std::vector<unsigned long long> &columns,
                                                 const std::vector<double> &values,
                                                 const std::vector<double> &b,
                                                 const std::string &method, double tolerance,
                                                 TrilinosReport &report, double &residual);
} // namespace cfm::dynamics
