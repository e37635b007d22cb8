// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// The partition of a per-rank model (issue 11 item 2): global numbers for its
// nodes and interface points, and its three exchanges on deal.II's
// Utilities::MPI::Partitioner, the one under LinearAlgebra::distributed::Vector.
//
// Numbering: each rank's owned nodes (points) get the global numbers offset_r +
// local index, offset_r the owned counts of the ranks before it, so that the owned
// range is contiguous as the partitioner wants it. A ghost's number is asked of
// its owner by the ghost's key (model.h: a node is (triangle, corner) or (vertex,
// group), a point (first cell, edge, end)), which both ranks form alike.
//
// The partitioner keeps ghost values in ascending global order, this rank's model
// in its own (cell) order: each exchange keeps the map between the two and a
// buffer of each, allocated once.
#include <cfm/dynamics/parallel.h>

#include <deal.II/base/index_set.h>
#include <deal.II/base/partitioner.h>

#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>
#include <unordered_map>

namespace cfm::dynamics
{
  namespace
  {
    using dealii::ArrayView;
    using dealii::IndexSet;

    class PartitionerHalo final : public HaloExchange
    {
    public:
      /// owned: this rank's range of global values; ghosts: (global value, the
      /// array entry that holds it here).
      PartitionerHalo(const std::size_t global_size, const std::size_t owned_begin,
                      const std::size_t owned_end,
                      std::vector<std::pair<std::size_t, unsigned>> ghosts, const MPI_Comm comm)
      {
        IndexSet owned(global_size), ghost_set(global_size);
        owned.add_range(owned_begin, owned_end);
        std::sort(ghosts.begin(), ghosts.end());
        std::vector<dealii::types::global_dof_index> indices;
        for (const auto &[global, local] : ghosts)
          {
            indices.push_back(dealii::types::global_dof_index(global));
            ghost_entry.push_back(local);
          }
        ghost_set.add_indices(indices.begin(), indices.end());
        ghost_set.compress();
        partitioner = std::make_unique<dealii::Utilities::MPI::Partitioner>(owned, ghost_set, comm);
        ghost_buffer.resize(ghost_entry.size());
        import_buffer.resize(partitioner->n_import_indices());
        owned_size = owned_end - owned_begin;
      }

      void run(std::vector<double> &data, const bool add) const override
      {
        const ArrayView<double> ghosts(ghost_buffer.data(), ghost_buffer.size());
        const ArrayView<double> staging(import_buffer.data(), import_buffer.size());
        const ArrayView<double> owned(data.data(), owned_size);
        if (!add)
          {
            partitioner->export_to_ghosted_array_start<double>(
              0, ArrayView<const double>(data.data(), owned_size), staging, ghosts, requests);
            partitioner->export_to_ghosted_array_finish<double>(ghosts, requests);
            for (std::size_t i = 0; i < ghost_entry.size(); ++i)
              data[ghost_entry[i]] = ghost_buffer[i];
          }
        else
          {
            for (std::size_t i = 0; i < ghost_entry.size(); ++i)
              ghost_buffer[i] = data[ghost_entry[i]];
            partitioner->import_from_ghosted_array_start<double>(dealii::VectorOperation::add, 0,
                                                                 ghosts, staging, requests);
            partitioner->import_from_ghosted_array_finish<double>(
              dealii::VectorOperation::add, ArrayView<const double>(staging.data(), staging.size()),
              owned, ghosts, requests);
          }
      }

      std::size_t ghost_values() const override { return ghost_entry.size(); }

      std::vector<unsigned> owned_targets() const override
      {
        std::vector<unsigned> out;
        for (const auto &[begin, end] : partitioner->import_indices())
          for (unsigned i = begin; i < end; ++i)
            out.push_back(i);
        std::sort(out.begin(), out.end());
        out.erase(std::unique(out.begin(), out.end()), out.end());
        return out;
      }

    private:
      std::unique_ptr<dealii::Utilities::MPI::Partitioner> partitioner;
      std::vector<unsigned>                                ghost_entry;
      std::size_t                                          owned_size = 0;
      mutable std::vector<double>                          ghost_buffer, import_buffer;
      mutable std::vector<MPI_Request>                     requests;
    };

    /// The global numbers of the items (nodes or points) [owned, owned + count) of
    /// this rank, asked of their owners by key; offset: this rank's first owned
    /// number. Collective.
    std::vector<std::uint64_t> numbers_from_owners(const std::vector<std::uint64_t> &key,
                                                   const std::vector<unsigned> &owner,
                                                   const std::size_t owned, const std::size_t count,
                                                   const std::uint64_t offset, const char *what,
                                                   const MPI_Comm comm, const int size)
    {
      std::unordered_map<std::uint64_t, std::uint64_t> mine;
      mine.reserve(owned);
      for (std::size_t i = 0; i < owned; ++i)
        mine.emplace(key[i], offset + i);
      // Questions grouped by owner, in item order within each.
      std::vector<int> ask_count(size, 0), answer_count(size, 0);
      for (std::size_t i = owned; i < owned + count; ++i)
        ++ask_count[owner[i]];
      std::vector<int> ask_offset(size + 1, 0), answer_offset(size + 1, 0);
      std::partial_sum(ask_count.begin(), ask_count.end(), ask_offset.begin() + 1);
      std::vector<std::uint64_t> question(count), slot(count);
      {
        std::vector<int> fill(ask_offset.begin(), ask_offset.end() - 1);
        for (std::size_t i = owned; i < owned + count; ++i)
          {
            const int at  = fill[owner[i]]++;
            question[at]  = key[i];
            slot[at]      = i - owned;
          }
      }
      MPI_Alltoall(ask_count.data(), 1, MPI_INT, answer_count.data(), 1, MPI_INT, comm);
      std::partial_sum(answer_count.begin(), answer_count.end(), answer_offset.begin() + 1);
      std::vector<std::uint64_t> asked(answer_offset.back());
      MPI_Alltoallv(question.data(), ask_count.data(), ask_offset.data(), MPI_UINT64_T, asked.data(),
                    answer_count.data(), answer_offset.data(), MPI_UINT64_T, comm);
      for (auto &k : asked)
        {
          const auto it = mine.find(k);
          if (it == mine.end())
            throw std::logic_error(std::string("per-rank model: a neighbour asked for a ") + what +
                                   " (key " + std::to_string(k) +
                                   ") that this rank does not own: the ownership rule differs "
                                   "between ranks");
          k = it->second;
        }
      std::vector<std::uint64_t> answer(count);
      MPI_Alltoallv(asked.data(), answer_count.data(), answer_offset.data(), MPI_UINT64_T,
                    question.data(), ask_count.data(), ask_offset.data(), MPI_UINT64_T, comm);
      for (std::size_t at = 0; at < count; ++at)
        answer[slot[at]] = question[at];
      return answer;
    }
  } // namespace

  Partition make_rank_partition(const model::Model &m, const int rank, const int size,
                                const MPI_Comm comm)
  {
    Partition p;
    p.rank = rank;
    p.size = size;
    if (int(m.rank) != p.rank)
      throw std::logic_error("per-rank model: built for rank " + std::to_string(m.rank) +
                             ", used on rank " + std::to_string(p.rank));
    p.cells  = {0, m.owned_cells};
    p.nodes  = {0, m.owned_nodes};
    p.points = {0, m.owned_points};

    unsigned long long owned[2] = {m.owned_nodes, m.owned_points}, offset[2] = {0, 0},
                       total[2] = {0, 0};
    MPI_Exscan(owned, offset, 2, MPI_UNSIGNED_LONG_LONG, MPI_SUM, comm);
    if (p.rank == 0)
      offset[0] = offset[1] = 0; // (MPI_Exscan leaves rank 0's undefined)
    MPI_Allreduce(owned, total, 2, MPI_UNSIGNED_LONG_LONG, MPI_SUM, comm);
    // deal.II is built with 32-bit global indices: 2 values per node, 4 per point.
    constexpr auto largest = std::numeric_limits<dealii::types::global_dof_index>::max();
    if (2 * total[0] >= largest || 4 * total[1] >= largest)
      throw std::invalid_argument(
        "per-rank model: " + std::to_string(total[0]) + " nodes and " + std::to_string(total[1]) +
        " interface points exceed deal.II's 32-bit global indices (this build's); at most " +
        std::to_string(largest / 4) + " points");

    const std::size_t n_ghost_points = m.n_interface_points - m.owned_points;
    const auto node_number  = numbers_from_owners(m.node_key, m.node_owner, m.owned_nodes,
                                                  m.ghost_nodes, offset[0], "node", comm, p.size);
    const auto point_number = numbers_from_owners(m.point_key, m.point_owner, m.owned_points,
                                                  n_ghost_points, offset[1], "point", comm, p.size);

    // Displacements of every ghost node; partial forces of the elastic ghost nodes
    // of owned cells (a breakable ghost node takes none from this rank's cells).
    std::vector<std::pair<std::size_t, unsigned>> node_values, shared_values, point_values;
    std::vector<char>                             of_owned_cell(m.n_nodes, 0);
    for (std::size_t c = 0; c < m.owned_cells; ++c)
      if (!m.cell_private_nodes[c])
        for (int j = 0; j < 3; ++j)
          of_owned_cell[m.cell_nodes[3 * c + j]] = 1;
    for (std::size_t i = 0; i < m.ghost_nodes; ++i)
      {
        const std::size_t n = m.owned_nodes + i;
        for (unsigned d = 0; d < 2; ++d)
          {
            node_values.emplace_back(2 * node_number[i] + d, unsigned(2 * n + d));
            if (of_owned_cell[n])
              shared_values.emplace_back(2 * node_number[i] + d, unsigned(2 * n + d));
          }
      }
    for (std::size_t i = 0; i < n_ghost_points; ++i)
      for (unsigned k = 0; k < 4; ++k) // both faces' forces (model::force_slot)
        point_values.emplace_back(4 * point_number[i] + k,
                                  unsigned(4 * (m.owned_points + i) + k));
    const std::size_t nodes_begin = 2 * offset[0], nodes_end = 2 * (offset[0] + m.owned_nodes);
    p.displacement.halo =
      std::make_shared<PartitionerHalo>(2 * total[0], nodes_begin, nodes_end, node_values, comm);
    p.shared_force.halo =
      std::make_shared<PartitionerHalo>(2 * total[0], nodes_begin, nodes_end, shared_values, comm);
    // (deal.II's index owner dictionary divides by the size of the index space: a
    // model without interface points has no point exchange at all.)
    if (total[1] > 0)
      p.point_force.halo = std::make_shared<PartitionerHalo>(
        4 * total[1], 4 * offset[1], 4 * (offset[1] + m.owned_points), point_values, comm);
    return p;
  }
} // namespace cfm::dynamics
