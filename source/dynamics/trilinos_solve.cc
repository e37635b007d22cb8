// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// include/cfm/dynamics/trilinos_solve.h. One deal.II translation unit.
#include <cfm/dynamics/trilinos_solve.h>

#include <deal.II/base/index_set.h>
#include <deal.II/lac/solver_control.h>
#include <deal.II/lac/trilinos_precondition.h>
#include <deal.II/lac/trilinos_solver.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>
#include <deal.II/lac/trilinos_sparsity_pattern.h>
#include <deal.II/lac/trilinos_vector.h>

#include <mpi.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <stdexcept>

namespace cfm::dynamics
{
  namespace
  {
    /// Solves with CG + ML (near-null space: the two translations of interleaved
    /// x, y rows) or Amesos's KLU; the caller's matrix and vectors.
    void solve_with(const dealii::TrilinosWrappers::SparseMatrix &K,
                    dealii::TrilinosWrappers::MPI::Vector       &x,
                    const dealii::TrilinosWrappers::MPI::Vector &rhs, const std::string &method,
                    const double tolerance, const std::size_t owned_rows,
                    const std::chrono::steady_clock::time_point t0, TrilinosReport &report)
    {
      using namespace dealii;
      using Clock = std::chrono::steady_clock;
      if (method == "amesos-klu" || method == "amesos-mumps")
        {
          // KLU: serial (Amesos gathers the matrix to one rank). MUMPS: the
          // distributed multifrontal LU, its rows where the ranks assembled them.
          SolverControl control(1, 0);
          TrilinosWrappers::SolverDirect::AdditionalData data(
            false, method == "amesos-klu" ? "Amesos_Klu" : "Amesos_Mumps");
          TrilinosWrappers::SolverDirect solver(control, data);
          solver.initialize(K);
          report.setup_seconds = std::chrono::duration<double>(Clock::now() - t0).count();
          const auto t1        = Clock::now();
          solver.solve(x, rhs);
          report.solve_seconds = std::chrono::duration<double>(Clock::now() - t1).count();
          report.iterations    = 0;
          return;
        }
      if (method != "cg-ml")
        throw std::runtime_error("trilinos_solve: unknown method '" + method +
                                 "' (allowed: cg-ml, amesos-klu, amesos-mumps)");
      TrilinosWrappers::PreconditionAMG::AdditionalData data;
      data.elliptic              = true;
      data.higher_order_elements = false;
      data.smoother_sweeps       = 2;
      data.aggregation_threshold = 1e-4;
      data.constant_modes.assign(2, std::vector<bool>(owned_rows, false)); // x and y translations
      for (std::size_t i = 0; i < owned_rows; ++i)
        data.constant_modes[i % 2][i] = true;
      TrilinosWrappers::PreconditionAMG amg;
      amg.initialize(K, data);
      report.setup_seconds = std::chrono::duration<double>(Clock::now() - t0).count();
      const auto    t1     = Clock::now();
      SolverControl control(100000, tolerance * rhs.l2_norm());
      TrilinosWrappers::SolverCG solver(control);
      try
        {
          solver.solve(K, x, rhs, amg);
        }
      catch (const std::exception &e)
        {
          throw std::runtime_error("static solve (cg-ml): CG stopped after " +
                                   std::to_string(control.last_step()) +
                                   " iterations short of the relative residual " +
                                   std::to_string(tolerance) + " (AztecOO: " +
                                   (std::string(e.what()).find("loss of precision") != std::string::npos ?
                                      "loss of precision" : "see below") +
                                   "); choose a larger tolerance or a direct solver (amesos-mumps, amesos-klu)\n" +
                                   e.what());
        }
      report.solve_seconds = std::chrono::duration<double>(Clock::now() - t1).count();
      report.iterations    = control.last_step();
    }
  } // namespace

  std::vector<double> trilinos_solve(const int n, const int *start, const int *rows,
                                     const double *values, const std::vector<double> &b,
                                     const std::string &method, const double tolerance,
                                     TrilinosReport &report)
  {
    using namespace dealii;
    // Epetra runs on MPI_COMM_SELF; a test or tool that did not start MPI gets
    // it started here and finalised at exit.
    int started = 0;
    MPI_Initialized(&started);
    if (!started)
      {
        MPI_Init(nullptr, nullptr);
        std::atexit([] {
          int finalized = 0;
          MPI_Finalized(&finalized);
          if (!finalized)
            MPI_Finalize();
        });
      }
    using Clock   = std::chrono::steady_clock;
    const auto t0 = Clock::now();
    IndexSet   all(n);
    all.add_range(0, n);
    // The full symmetric pattern from the lower triangle.
    TrilinosWrappers::SparsityPattern pattern(all, MPI_COMM_SELF);
    for (int j = 0; j < n; ++j)
      for (int k = start[j]; k < start[j + 1]; ++k)
        {
          pattern.add(rows[k], j);
          pattern.add(j, rows[k]);
        }
    pattern.compress();
    TrilinosWrappers::SparseMatrix K;
    K.reinit(pattern);
    for (int j = 0; j < n; ++j)
      for (int k = start[j]; k < start[j + 1]; ++k)
        {
          K.set(rows[k], j, values[k]);
          if (rows[k] != j)
            K.set(j, rows[k], values[k]);
        }
    K.compress(VectorOperation::insert);
    TrilinosWrappers::MPI::Vector x(all, MPI_COMM_SELF), rhs(all, MPI_COMM_SELF);
    for (int i = 0; i < n; ++i)
      rhs[i] = b[i];
    rhs.compress(VectorOperation::insert);

    solve_with(K, x, rhs, method, tolerance, std::size_t(n), t0, report);
    std::vector<double> result(n);
    for (int i = 0; i < n; ++i)
      result[i] = x[i];
    return result;
  }

  std::vector<double> trilinos_solve_distributed(const MPI_Comm comm, const unsigned long long first_row,
                                                 const unsigned long long owned_rows,
                                                 const unsigned long long global_rows,
                                                 const std::vector<unsigned long long> &rows,
                                                 const std::vector<unsigned long long> &columns,
                                                 const std::vector<double> &values,
                                                 const std::vector<double> &b,
                                                 const std::string &method, const double tolerance,
                                                 TrilinosReport &report, double &residual)
  {
    using namespace dealii;
    const auto t0 = std::chrono::steady_clock::now();
    IndexSet   owned(global_rows), writable(global_rows);
    owned.add_range(first_row, first_row + owned_rows);
    // The rows this rank adds to (its own and its cells' neighbours' nodes), for
    // Epetra's FE assembly, which sends the others' entries to their owners.
    std::vector<types::global_dof_index> touched(rows.begin(), rows.end());
    std::sort(touched.begin(), touched.end());
    touched.erase(std::unique(touched.begin(), touched.end()), touched.end());
    writable.add_indices(touched.begin(), touched.end());
    writable.add_range(first_row, first_row + owned_rows);
    writable.compress();
    TrilinosWrappers::SparsityPattern pattern(owned, owned, writable, comm);
    for (std::size_t k = 0; k < rows.size(); ++k)
      pattern.add(rows[k], columns[k]);
    pattern.compress();
    TrilinosWrappers::SparseMatrix K;
    K.reinit(pattern);
    for (std::size_t k = 0; k < rows.size(); ++k)
      K.add(rows[k], columns[k], values[k]);
    K.compress(VectorOperation::add);
    TrilinosWrappers::MPI::Vector x(owned, comm), rhs(owned, comm);
    for (std::size_t i = 0; i < owned_rows; ++i)
      rhs[first_row + i] = b[i];
    rhs.compress(VectorOperation::insert);
    report.nonzeros = K.n_nonzero_elements();
    solve_with(K, x, rhs, method, tolerance, owned_rows, t0, report);
    TrilinosWrappers::MPI::Vector r(owned, comm);
    K.vmult(r, x);
    r -= rhs;
    residual = r.l2_norm() / std::max(rhs.l2_norm(), 1e-300);
    std::vector<double> result(owned_rows);
    for (std::size_t i = 0; i < owned_rows; ++i)
      result[i] = x[first_row + i];
    return result;
  }
} // namespace cfm::dynamics
