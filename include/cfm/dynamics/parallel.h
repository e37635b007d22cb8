// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// Distribution of a model over MPI ranks, in one of two ways. Replicated: every
// rank holds the whole model (as deal.II's parallel::shared triangulation does) and
// full-length state arrays, and computes only what it owns: a contiguous range of
// cells in Morton order, and the nodes and interface points whose first cell is in
// that range (also contiguous, since nodes and points are numbered in cell order,
// see model.cc). Per rank (issue 11): each rank holds the model of its METIS part
// and one ghost layer (model::build_model of a mesh::MeshPiece), whose owned cells,
// nodes and points are prefixes of its arrays, and the exchanges run through
// deal.II's Utilities::MPI::Partitioner (source/dynamics/halo_exchange.cc). Either
// way each step exchanges only what neighbours need: interface forces, partial
// forces of shared nodes, and displacements.
#pragma once

#include <cfm/model/model.h>

#include <mpi.h>

#include <algorithm>
#include <cstring>
#include <memory>
#include <string>
#include <type_traits>
#include <vector>

namespace cfm::dynamics
{
  struct Range
  {
    std::size_t begin = 0, end = 0;
    bool        contains(std::size_t i) const { return i >= begin && i < end; }
  };

  /// The exchange of a per-rank model: the owned entries are a prefix of the
  /// array, the ghost entries anywhere after it.
  struct HaloExchange
  {
    virtual ~HaloExchange() = default;
    /// add = false: each ghost entry receives its owner's value; add = true: each
    /// ghost entry is added to its owner's (and left as it was here).
    virtual void run(std::vector<double> &data, bool add) const = 0;
    /// Doubles this rank receives (add = false) per run.
    virtual std::size_t ghost_values() const = 0;
    /// The owned entries that other ranks hold as ghosts (what add = true adds to).
    virtual std::vector<unsigned> owned_targets() const = 0;
  };

  /// Point-to-point exchange of 2 doubles per index with every peer.
  struct Exchange
  {
    std::vector<int>                   peers;
    std::vector<std::vector<unsigned>> send, receive; ///< indices, per peer
    std::shared_ptr<const HaloExchange> halo; ///< a per-rank model's (then the lists are empty)
    /// data[2 i], data[2 i + 1] of the listed indices go to / come from each peer;
    /// received values overwrite (add = false) or are added (add = true).
    void run(std::vector<double> &data, bool add) const;
    bool empty() const { return peers.empty() && !halo; }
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
  /// initialised, e.g. in unit tests): of a per-rank model (model.partitioned)
  /// through make_rank_partition, else by Morton chunks of the replicated model.
  Partition make_partition(const model::Model &model);

  /// A per-rank model's partition (collective over comm, of which this process
  /// is `rank` of `size`): the owned prefixes as ranges; the ranks number nodes and
  /// points globally (owned ones contiguous per rank, in rank order, found by
  /// their keys) and exchange through deal.II partitioners.
  Partition make_rank_partition(const model::Model &model, int rank, int size, MPI_Comm comm);

  /// Whether some rank of comm failed (a non-empty `failure`); if so, `failure`
  /// becomes the lowest failing rank's message on every rank. Collective.
  bool first_failure(std::string &failure, MPI_Comm comm);

  /// The communicator the solver uses (MPI_COMM_WORLD unless restricted).
  MPI_Comm solver_communicator();

  /// Plain records sent to other ranks of comm (one MPI_Alltoallv): out[r] goes
  /// to rank r; returns what every rank sent here, end to end in rank order, and
  /// with `from` each record's source rank. With one entry in `out` (one rank,
  /// or a whole model on this process alone) no MPI call: out[0] itself. More
  /// than 2 GiB through one rank is refused on every rank. Collective.
  std::vector<char> exchange_bytes(const std::vector<std::vector<char>> &out,
                                   std::vector<std::size_t> &bytes_from, MPI_Comm comm);
  template <typename T>
  std::vector<T> exchange_records(const std::vector<std::vector<T>> &out, std::vector<int> *from = nullptr,
                                  MPI_Comm comm = solver_communicator())
  {
    static_assert(std::is_trivially_copyable_v<T>, "records travel as bytes");
    if (out.size() == 1)
      {
        if (from)
          from->assign(out[0].size(), 0);
        return out[0];
      }
    std::vector<std::vector<char>> bytes(out.size());
    for (std::size_t r = 0; r < out.size(); ++r)
      {
        bytes[r].resize(out[r].size() * sizeof(T));
        if (!out[r].empty())
          std::memcpy(bytes[r].data(), out[r].data(), bytes[r].size());
      }
    std::vector<std::size_t> bytes_from;
    const auto               in = exchange_bytes(bytes, bytes_from, comm);
    std::vector<T>           records(in.size() / sizeof(T));
    if (!records.empty())
      std::memcpy(records.data(), in.data(), in.size());
    if (from)
      {
        from->clear();
        for (std::size_t r = 0; r < bytes_from.size(); ++r)
          from->insert(from->end(), bytes_from[r] / sizeof(T), int(r));
      }
    return records;
  }

  /// Rank 0's plain records on every rank of comm (the others' vectors resized
  /// to them). Collective.
  template <typename T>
  void broadcast_records(std::vector<T> &x, MPI_Comm comm = solver_communicator())
  {
    static_assert(std::is_trivially_copyable_v<T>, "records travel as bytes");
    unsigned long long n = x.size();
    MPI_Bcast(&n, 1, MPI_UNSIGNED_LONG_LONG, 0, comm);
    x.resize(n);
    auto                 *bytes = reinterpret_cast<char *>(x.data());
    const std::size_t     total = n * sizeof(T);
    constexpr std::size_t piece = std::size_t(1) << 30; // (MPI counts are ints)
    for (std::size_t at = 0; at < total; at += piece)
      MPI_Bcast(bytes + at, int(std::min(piece, total - at)), MPI_CHAR, 0, comm);
  }

  /// Sets a per-rank model's total_cells and total_points (collective).
  void count_over_ranks(model::Model &model);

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

  /// Every rank's `mine`, end to end in rank order, on every rank (all) or on
  /// rank 0 only (to_root: the others get an empty vector). Collective.
  std::vector<double> gather_all(const std::vector<double> &mine, const Partition &partition);
  std::vector<double> gather_to_root(const std::vector<double> &mine, const Partition &partition);
  /// Rank 0's values on every rank, in place (no-op on one rank).
  void broadcast_from_root(double *values, std::size_t count, const Partition &partition);

  /// The bodies of the whole model when the points flagged in `broken` no longer
  /// hold (model::bodies' rule: cells joined by shared nodes or by an edge with an
  /// intact point), on any rank count. Per local cell a label that is the same on
  /// every rank holding the cell and unique to its body in the whole model (a
  /// whole model: 0..count-1; a part: the body's lowest mesh triangle), and the
  /// whole model's count. A part reads `broken` of its owned points only: every
  /// point's owner holds both its cells, and every cell pair that shares a node
  /// is local on the owner of either, so the parts' unions, joined through the
  /// cells they have in common, are the whole model's. Collective.
  struct BodyLabels
  {
    std::size_t           count = 0;
    std::vector<unsigned> of_cell;
  };
  BodyLabels bodies_over_ranks(const model::Model &model, const std::vector<unsigned char> &broken,
                               const Partition &partition);

  /// Rank and size in the communicator the solver uses (MPI_COMM_WORLD unless
  /// restricted; 0 and 1 when MPI is not initialised).
  int mpi_rank();
  int mpi_size();
  /// Makes this process a world of its own (for benchmarks that time 1 rank
  /// inside a 2-rank launch), or undoes it.
  void restrict_to_this_rank(bool on);
} // namespace cfm::dynamics
