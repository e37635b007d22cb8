// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
#include <cfm/dynamics/parallel.h>
#include <cfm/model/fields.h>

#include <mpi.h>

#include <algorithm>
#include <map>
#include <numeric>
#include <set>
#include <stdexcept>
#include <unordered_map>

namespace cfm::dynamics
{
  namespace
  {
    MPI_Comm communicator = MPI_COMM_WORLD;

    bool mpi_active()
    {
      int initialised = 0, finalised = 0;
      MPI_Initialized(&initialised);
      MPI_Finalized(&finalised);
      return initialised && !finalised;
    }

    int owner_of(const std::vector<std::size_t> &begin, std::size_t i)
    {
      return int(std::upper_bound(begin.begin(), begin.end(), i) - begin.begin()) - 1;
    }

    // From what each rank needs (per owner), build who sends what to whom.
    Exchange build(const std::map<int, std::set<unsigned>> &needs, const Partition &p)
    {
      Exchange e;
      std::vector<int> send_counts(p.size, 0), receive_counts(p.size, 0);
      for (const auto &[owner, indices] : needs)
        receive_counts[owner] = int(indices.size());
      MPI_Alltoall(receive_counts.data(), 1, MPI_INT, send_counts.data(), 1, MPI_INT, communicator);
      std::vector<MPI_Request> requests;
      std::vector<std::vector<unsigned>> send(p.size), receive(p.size);
      for (const auto &[owner, indices] : needs)
        {
          receive[owner].assign(indices.begin(), indices.end());
          requests.emplace_back();
          MPI_Isend(receive[owner].data(), int(receive[owner].size()), MPI_UNSIGNED, owner, 7,
                    communicator, &requests.back());
        }
      for (int r = 0; r < p.size; ++r)
        if (send_counts[r] > 0)
          {
            send[r].resize(send_counts[r]);
            MPI_Recv(send[r].data(), send_counts[r], MPI_UNSIGNED, r, 7, communicator,
                     MPI_STATUS_IGNORE);
          }
      MPI_Waitall(int(requests.size()), requests.data(), MPI_STATUSES_IGNORE);
      for (int r = 0; r < p.size; ++r)
        if (!send[r].empty() || !receive[r].empty())
          {
            e.peers.push_back(r);
            e.send.push_back(std::move(send[r]));
            e.receive.push_back(std::move(receive[r]));
          }
      return e;
    }
  } // namespace

  void restrict_to_this_rank(const bool on) { communicator = on ? MPI_COMM_SELF : MPI_COMM_WORLD; }

  MPI_Comm solver_communicator() { return communicator; }

  bool first_failure(std::string &failure, const MPI_Comm comm)
  {
    int rank = 0, ranks = 1;
    if (mpi_active())
      MPI_Comm_rank(comm, &rank), MPI_Comm_size(comm, &ranks);
    if (ranks == 1)
      return !failure.empty();
    int who = failure.empty() ? ranks : rank;
    MPI_Allreduce(MPI_IN_PLACE, &who, 1, MPI_INT, MPI_MIN, comm);
    if (who == ranks)
      return false;
    int length = int(failure.size());
    MPI_Bcast(&length, 1, MPI_INT, who, comm);
    failure.resize(std::size_t(length));
    MPI_Bcast(failure.data(), length, MPI_CHAR, who, comm);
    return true;
  }

  std::vector<char> exchange_bytes(const std::vector<std::vector<char>> &out,
                                   std::vector<std::size_t> &bytes_from, const MPI_Comm comm)
  {
    const int        ranks = int(out.size());
    std::vector<int> send_counts(ranks), send_at(ranks), receive_counts(ranks), receive_at(ranks);
    unsigned long long most[2] = {0, 0}; // sent, received: MPI counts are ints
    for (int r = 0; r < ranks; ++r)
      most[0] += out[r].size();
    const bool        fits = most[0] < (1ull << 31);
    std::vector<char> flat;
    if (fits)
      {
        flat.reserve(std::size_t(most[0]));
        for (int r = 0; r < ranks; ++r)
          {
            send_at[r]     = int(flat.size());
            send_counts[r] = int(out[r].size());
            flat.insert(flat.end(), out[r].begin(), out[r].end());
          }
      }
    MPI_Alltoall(send_counts.data(), 1, MPI_INT, receive_counts.data(), 1, MPI_INT, comm);
    for (int r = 0; r < ranks; ++r)
      most[1] += (unsigned long long)receive_counts[r];
    MPI_Allreduce(MPI_IN_PLACE, most, 2, MPI_UNSIGNED_LONG_LONG, MPI_MAX, comm);
    if (most[0] >= (1ull << 31) || most[1] >= (1ull << 31))
      throw std::runtime_error("an exchange between the ranks moves more than 2 GiB through one "
                               "rank; run on more ranks");
    int total = 0;
    for (int r = 0; r < ranks; ++r)
      receive_at[r] = total, total += receive_counts[r];
    std::vector<char> in(static_cast<std::size_t>(total));
    MPI_Alltoallv(flat.data(), send_counts.data(), send_at.data(), MPI_BYTE, in.data(),
                  receive_counts.data(), receive_at.data(), MPI_BYTE, comm);
    bytes_from.assign(receive_counts.begin(), receive_counts.end());
    return in;
  }

  void count_over_ranks(model::Model &m)
  {
    unsigned long long counts[2] = {m.owned_cells, m.owned_points};
    if (mpi_active())
      MPI_Allreduce(MPI_IN_PLACE, counts, 2, MPI_UNSIGNED_LONG_LONG, MPI_SUM, communicator);
    m.total_cells  = counts[0];
    m.total_points = counts[1];
  }

  int mpi_rank()
  {
    int r = 0;
    if (mpi_active())
      MPI_Comm_rank(communicator, &r);
    return r;
  }

  int mpi_size()
  {
    int s = 1;
    if (mpi_active())
      MPI_Comm_size(communicator, &s);
    return s;
  }

  void Exchange::run(std::vector<double> &data, const bool add) const
  {
    if (halo)
      return halo->run(data, add);
    if (peers.empty())
      return;
    std::vector<std::vector<double>> out(peers.size()), in(peers.size());
    std::vector<MPI_Request>         requests(2 * peers.size());
    for (std::size_t k = 0; k < peers.size(); ++k)
      {
        in[k].resize(2 * receive[k].size());
        MPI_Irecv(in[k].data(), int(in[k].size()), MPI_DOUBLE, peers[k], 11, communicator,
                  &requests[2 * k]);
        out[k].resize(2 * send[k].size());
        for (std::size_t i = 0; i < send[k].size(); ++i)
          {
            out[k][2 * i]     = data[2 * send[k][i]];
            out[k][2 * i + 1] = data[2 * send[k][i] + 1];
          }
        MPI_Isend(out[k].data(), int(out[k].size()), MPI_DOUBLE, peers[k], 11, communicator,
                  &requests[2 * k + 1]);
      }
    MPI_Waitall(int(requests.size()), requests.data(), MPI_STATUSES_IGNORE);
    for (std::size_t k = 0; k < peers.size(); ++k)
      for (std::size_t i = 0; i < receive[k].size(); ++i)
        for (int d = 0; d < 2; ++d)
          {
            double &target = data[2 * receive[k][i] + d];
            target         = add ? target + in[k][2 * i + d] : in[k][2 * i + d];
          }
  }

  Partition make_partition(const model::Model &m)
  {
    if (m.partitioned)
      return make_rank_partition(m, mpi_rank(), mpi_size(), communicator);
    Partition p;
    p.rank = mpi_rank();
    p.size = mpi_size();
    std::vector<std::size_t> cell_begin(p.size + 1);
    for (int r = 0; r <= p.size; ++r)
      cell_begin[r] = m.n_cells * std::size_t(r) / std::size_t(p.size);
    p.cells = {cell_begin[p.rank], cell_begin[p.rank + 1]};

    // A node belongs to the rank of its first cell; nodes are numbered in cell
    // order, so each rank's nodes form one range. Likewise interface points, which
    // are ordered by the smaller of their two cells.
    std::vector<std::size_t> first_cell(m.n_nodes, m.n_cells);
    for (std::size_t c = 0; c < m.n_cells; ++c)
      for (int j = 0; j < 3; ++j)
        first_cell[m.cell_nodes[3 * c + j]] = std::min(first_cell[m.cell_nodes[3 * c + j]], c);
    p.node_begin.assign(p.size + 1, m.n_nodes);
    p.point_begin.assign(p.size + 1, m.n_interface_points);
    for (std::size_t n = m.n_nodes; n-- > 0;)
      p.node_begin[owner_of(cell_begin, first_cell[n])] = n;
    auto point_cell = [&](std::size_t q) {
      return std::min(first_cell[m.point_nodes[2 * q]], first_cell[m.point_nodes[2 * q + 1]]);
    };
    for (std::size_t q = m.n_interface_points; q-- > 0;)
      p.point_begin[owner_of(cell_begin, point_cell(q))] = q;
    for (int r = p.size - 1; r >= 0; --r) // ranks that own nothing
      {
        p.node_begin[r]  = std::min(p.node_begin[r], p.node_begin[r + 1]);
        p.point_begin[r] = std::min(p.point_begin[r], p.point_begin[r + 1]);
      }
    p.nodes  = {p.node_begin[p.rank], p.node_begin[p.rank + 1]};
    p.points = {p.point_begin[p.rank], p.point_begin[p.rank + 1]};
    if (p.size == 1)
      return p;

    // Check the ranges really are what the owners are (numbering in cell order).
    for (std::size_t n = 0; n < m.n_nodes; ++n)
      if (owner_of(p.node_begin, n) != owner_of(cell_begin, first_cell[n]))
        throw std::logic_error("partition: nodes are not numbered in cell order");

    std::map<int, std::set<unsigned>> need_u, need_force, need_shared;
    for (std::size_t q = p.points.begin; q < p.points.end; ++q)
      for (int side = 0; side < 2; ++side)
        {
          const unsigned n = m.point_nodes[2 * q + side];
          if (!p.nodes.contains(n))
            need_u[owner_of(p.node_begin, n)].insert(n);
        }
    for (std::size_t c = p.cells.begin; c < p.cells.end; ++c)
      if (!m.cell_private_nodes[c])
        for (int j = 0; j < 3; ++j)
          {
            const unsigned n = m.cell_nodes[3 * c + j];
            if (!p.nodes.contains(n))
              {
                need_u[owner_of(p.node_begin, n)].insert(n);
                // This rank's cells add to n; its owner must receive that part.
                need_shared[owner_of(p.node_begin, n)].insert(n);
              }
          }
    for (std::size_t n = p.nodes.begin; n < p.nodes.end; ++n)
      for (unsigned k = m.node_point_offset[n]; k < m.node_point_offset[n + 1]; ++k)
        {
          // The face's force slot (model::force_slot): Exchange moves 2 doubles
          // per index, one face's force.
          const int      slot = model::force_slot(m.node_point_signed[k]);
          const unsigned q    = unsigned(slot / 2);
          if (!p.points.contains(q))
            need_force[owner_of(p.point_begin, q)].insert(unsigned(slot));
        }
    p.displacement = build(need_u, p);
    p.point_force  = build(need_force, p);
    // Shared forces flow the other way: what I "need" to send is what the owner
    // receives. Build as if the owner needed it, then swap the directions.
    p.shared_force = build(need_shared, p);
    std::swap(p.shared_force.send, p.shared_force.receive);
    return p;
  }

  void sum_over_ranks(double *values, const std::size_t count, const Partition &p)
  {
    if (p.size > 1)
      MPI_Allreduce(MPI_IN_PLACE, values, int(count), MPI_DOUBLE, MPI_SUM, communicator);
  }

  void max_over_ranks(double *values, const std::size_t count, const Partition &p)
  {
    if (p.size > 1)
      MPI_Allreduce(MPI_IN_PLACE, values, int(count), MPI_DOUBLE, MPI_MAX, communicator);
  }

  void gather_bytes(void *data, const std::size_t item_bytes, const std::vector<std::size_t> &begin,
                    const Partition &p)
  {
    if (p.size == 1)
      return;
    std::vector<int> counts(p.size), displs(p.size);
    for (int r = 0; r < p.size; ++r)
      {
        counts[r] = int((begin[r + 1] - begin[r]) * item_bytes);
        displs[r] = int(begin[r] * item_bytes);
      }
    MPI_Allgatherv(MPI_IN_PLACE, 0, MPI_BYTE, data, counts.data(), displs.data(), MPI_BYTE,
                   communicator);
  }

  void gather_segments(std::vector<double> &data, const std::size_t per_item,
                       const std::vector<std::size_t> &begin, const Partition &p)
  {
    gather_bytes(data.data(), per_item * sizeof(double), begin, p);
  }

  namespace
  {
    std::vector<double> gather(const std::vector<double> &mine, const Partition &p, const bool all)
    {
      if (p.size == 1)
        return mine;
      const int        count = int(mine.size());
      std::vector<int> counts(p.size), displs(p.size, 0);
      if (all)
        MPI_Allgather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, communicator);
      else
        MPI_Gather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, communicator);
      std::partial_sum(counts.begin(), counts.end() - 1, displs.begin() + 1);
      std::vector<double> out(all || p.rank == 0 ? std::size_t(displs.back() + counts.back()) : 0);
      if (all)
        MPI_Allgatherv(mine.data(), count, MPI_DOUBLE, out.data(), counts.data(), displs.data(),
                       MPI_DOUBLE, communicator);
      else
        MPI_Gatherv(mine.data(), count, MPI_DOUBLE, out.data(), counts.data(), displs.data(),
                    MPI_DOUBLE, 0, communicator);
      return out;
    }
  } // namespace

  std::vector<double> gather_all(const std::vector<double> &mine, const Partition &p)
  {
    return gather(mine, p, true);
  }

  std::vector<double> gather_to_root(const std::vector<double> &mine, const Partition &p)
  {
    return gather(mine, p, false);
  }

  void broadcast_from_root(double *values, const std::size_t count, const Partition &p)
  {
    if (p.size > 1)
      MPI_Bcast(values, int(count), MPI_DOUBLE, 0, communicator);
  }

  BodyLabels bodies_over_ranks(const model::Model &m, const std::vector<unsigned char> &broken,
                               const Partition &p)
  {
    if (!m.partitioned)
      {
        // Every rank holds the whole model and the whole `broken` (replicated).
        auto b = model::bodies(m, broken);
        return {b.count, std::move(b.of_cell)};
      }
    // This part's pieces: every local cell joins its nodes, every owned intact
    // point its two faces' nodes.
    const auto piece = model::node_pieces(m, broken, m.owned_points);
    const auto find  = [&](const unsigned n) { return piece[n]; };
    // Each local piece is labelled by its lowest mesh triangle.
    constexpr unsigned    none = unsigned(-1);
    std::vector<unsigned> label(m.n_nodes, none);
    for (std::size_t c = 0; c < m.n_cells; ++c)
      {
        unsigned &l = label[find(m.cell_nodes[3 * c])];
        l           = std::min(l, m.cell_mesh_index[c]);
      }
    // The cells other parts also hold (ghost cells, and owned cells at a vertex
    // of one) say which piece they are in here; a cell in two pieces (here and
    // on a neighbour) joins them.
    std::unordered_map<unsigned, char> vertex_of_ghost;
    for (std::size_t c = m.owned_cells; c < m.n_cells; ++c)
      for (int j = 0; j < 3; ++j)
        vertex_of_ghost.emplace(m.node_vertex[m.cell_nodes[3 * c + j]], 1);
    std::vector<double> mine;
    for (std::size_t c = 0; c < m.n_cells; ++c)
      {
        bool shared = c >= m.owned_cells;
        for (int j = 0; j < 3 && !shared; ++j)
          shared = vertex_of_ghost.count(m.node_vertex[m.cell_nodes[3 * c + j]]) != 0;
        if (shared)
          mine.insert(mine.end(), {double(m.cell_mesh_index[c]), double(label[find(m.cell_nodes[3 * c])])});
      }
    const auto pairs = gather_all(mine, p);
    // The same union-find on every rank over the shared cells and the labels,
    // the lowest triangle of a set its root.
    std::vector<unsigned> ids;
    for (const double x : pairs)
      ids.push_back(unsigned(x));
    std::sort(ids.begin(), ids.end());
    ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
    const auto index = [&](const unsigned id) {
      return unsigned(std::lower_bound(ids.begin(), ids.end(), id) - ids.begin());
    };
    std::vector<unsigned> root(ids.size());
    std::iota(root.begin(), root.end(), 0u);
    const auto find_id = [&](unsigned i) {
      while (root[i] != i)
        i = root[i] = root[root[i]];
      return i;
    };
    for (std::size_t k = 0; k + 1 < pairs.size(); k += 2)
      {
        const unsigned a = find_id(index(unsigned(pairs[k]))), b = find_id(index(unsigned(pairs[k + 1])));
        if (a != b)
          root[std::max(a, b)] = std::min(a, b); // ids ascend: the lower index is the lower triangle
      }
    BodyLabels out;
    out.of_cell.resize(m.n_cells);
    for (std::size_t c = 0; c < m.n_cells; ++c)
      {
        const unsigned l = label[find(m.cell_nodes[3 * c])];
        const auto     it = std::lower_bound(ids.begin(), ids.end(), l);
        out.of_cell[c] = it != ids.end() && *it == l ? ids[find_id(unsigned(it - ids.begin()))] : l;
      }
    // A body is counted by the owner of its lowest triangle (a cell of it).
    double count = 0;
    for (std::size_t c = 0; c < m.owned_cells; ++c)
      count += out.of_cell[c] == m.cell_mesh_index[c];
    sum_over_ranks(&count, 1, p);
    out.count = std::size_t(count + 0.5);
    return out;
  }
} // namespace cfm::dynamics
