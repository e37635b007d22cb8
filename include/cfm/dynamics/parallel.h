// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// Distribution of a model over MPI ranks. Every rank holds the whole model (as
// deal.II's parallel::shared triangulation does) and full-length state arrays; it
// computes only what it owns: a contiguous range of cells in Morton order, and the
// nodes and interface points whose first cell is in that range (also contiguous,
// since nodes and points are numbered in cell order, see model.cc). Each step
// exchanges only what neighbours need: interface forces, partial forces of shared
// nodes, and displacements.
#pragma once

#include <cfm/model/model.h>

#include <vector>

namespace cfm::dynamics
{
  struct Range
  {
    std::size_t begin = 0, end = 0;
    bool        contains(std::size_t i) const { return i >= begin && i < end; }
  };

  /// Point-to-point exchange of 2 doubles per index with every peer.
  struct Exchange
  {
    std::vector<int>                   peers;
    std::vector<std::vector<unsigned>> send, receive; ///< indices, per peer
    /// data[2 i], data[2 i + 1] of the listed indices go to / come from each peer;
    /// received values overwrite (add = false) or are added (add = true).
    void run(std::vector<double> &data, bool add) const;
    bool empty() const { return peers.empty(); }
  };

  struct Partition
  {
    int   rank = 0, size = 1;
    Range cells, nodes, points;
    std::vector<std::size_t> node_begin, point_begin; ///< per rank, size + 1 entries

    Exchange displacement;   ///< u of owned nodes that others read
    Exchange point_force;    ///< forces of owned points that others' nodes gather
    Exchange shared_force;   ///< partial forces on shared nodes owned elsewhere (added)

    bool parallel() const { return size > 1; }
  };

  /// The partition of `model` over MPI_COMM_WORLD (one rank if MPI is not
  /// initialised, e.g. in unit tests).
  Partition make_partition(const model::Model &model);

  /// Sum over ranks, in place (no-op on one rank).
  void sum_over_ranks(double *values, std::size_t count, const Partition &partition);
  /// Maximum over ranks, in place (no-op on one rank).
  void max_over_ranks(double *values, std::size_t count, const Partition &partition);

  /// Gathers the owned segments of a per-node (2 doubles) or per-point array on
  /// every rank, so that each holds the full array (for output).
  void gather_segments(std::vector<double> &data, std::size_t per_item,
                       const std::vector<std::size_t> &begin, const Partition &partition);
  void gather_bytes(void *data, std::size_t item_bytes, const std::vector<std::size_t> &begin,
                    const Partition &partition);

  /// Rank and size in the communicator the solver uses (MPI_COMM_WORLD unless
  /// restricted; 0 and 1 when MPI is not initialised).
  int mpi_rank();
  int mpi_size();
  /// Makes this process a world of its own (for benchmarks that time 1 rank
  /// inside a 2-rank launch), or undoes it.
  void restrict_to_this_rank(bool on);
} // namespace cfm::dynamics
