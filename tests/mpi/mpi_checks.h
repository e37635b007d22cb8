// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// The MPI tests' checks: a failed check prints what failed and on which rank (the
// first 20 per rank); finish_checks() sums the failures over the ranks, prints the
// verdict on rank 0, finalises MPI and returns the exit code.
#pragma once

#include <mpi.h>

#include <cstdio>
#include <string>

namespace cfm::test
{
  inline int &mpi_failures()
  {
    static int failures = 0;
    return failures;
  }

  inline void check(const bool ok, const std::string &what)
  {
    if (ok)
      return;
    int rank = 0;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    if (++mpi_failures() <= 20)
      std::printf("FAIL (rank %d): %s\n", rank, what.c_str());
  }

  inline int finish_checks()
  {
    int total = 0, rank = 0;
    MPI_Allreduce(&mpi_failures(), &total, 1, MPI_INT, MPI_SUM, MPI_COMM_WORLD);
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    if (rank == 0)
      std::printf(total ? "%d checks failed\n" : "all checks passed\n", total);
    MPI_Finalize();
    return total ? 1 : 0;
  }
} // namespace cfm::test
