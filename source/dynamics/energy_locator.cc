// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
#include <cfm/dynamics/energy_locator.h>

#include <cfm/dynamics/parallel.h>

#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <vector>

namespace cfm::dynamics
{
  KineticHotSpot locate_kinetic_energy(const model::Model &m, const ExplicitSolver &solver,
                                       const double radius)
  {
    // A per-rank model: each rank looks at its owned nodes (their state is
    // current), the fastest over the ranks wins, and its owner says where it is
    // and which interfaces meet there (collective).
    const bool        split = m.partitioned && solver.ranks().parallel();
    const MPI_Comm    comm  = solver_communicator();
    const std::size_t nodes = split ? m.owned_nodes : m.n_nodes;
    const auto       &v = solver.velocity(), &u = solver.displacement();
    KineticHotSpot    h;
    double            v2_max = -1;
    for (std::size_t n = 0; n < nodes; ++n)
      {
        const double v2 = v[2 * n] * v[2 * n] + v[2 * n + 1] * v[2 * n + 1];
        h.total += 0.5 * m.mass[n] * v2;
        if (v2 > v2_max)
          v2_max = v2, h.node = n;
      }
    int rank = 0, owner = 0;
    if (split)
      {
        MPI_Comm_rank(comm, &rank);
        MPI_Allreduce(MPI_IN_PLACE, &h.total, 1, MPI_DOUBLE, MPI_SUM, comm);
        struct
        {
          double v2;
          int    rank;
        } fastest = {v2_max, rank};
        MPI_Allreduce(MPI_IN_PLACE, &fastest, 1, MPI_DOUBLE_INT, MPI_MAXLOC, comm);
        v2_max = fastest.v2, owner = fastest.rank;
      }
    if (!(h.total > 0))
      return h;
    h.speed = std::sqrt(v2_max);
    double where[2] = {0, 0};
    if (rank == owner)
      {
        where[0] = m.reference_position[2 * h.node] + u[2 * h.node];
        where[1] = m.reference_position[2 * h.node + 1] + u[2 * h.node + 1];
      }
    if (split)
      MPI_Bcast(where, 2, MPI_DOUBLE, owner, comm);
    h.x = where[0], h.y = where[1];
    double near = 0;
    for (std::size_t n = 0; n < nodes; ++n)
      {
        const double dx = m.reference_position[2 * n] + u[2 * n] - h.x,
                     dy = m.reference_position[2 * n + 1] + u[2 * n + 1] - h.y;
        if (dx * dx + dy * dy <= radius * radius)
          near += 0.5 * m.mass[n] * (v[2 * n] * v[2 * n] + v[2 * n + 1] * v[2 * n + 1]);
      }
    if (split)
      MPI_Allreduce(MPI_IN_PLACE, &near, 1, MPI_DOUBLE, MPI_SUM, comm);
    h.share = near / h.total;
    // The node's interface points: their laws from the owner; whether they failed
    // from each point's owner (a neighbour's point's history is not current here).
    std::vector<std::uint64_t> keys;
    if (rank == owner)
      for (unsigned k = m.node_point_offset[h.node]; k < m.node_point_offset[h.node + 1]; ++k)
        {
          const auto p = std::size_t(std::abs(m.node_point_signed[k]) - 1);
          ++h.points;
          if (split)
            keys.push_back(m.point_key[p]);
          const unsigned    l    = m.point_law[p];
          const std::string name = (l < m.law_names.size() ? m.law_names[l] : std::to_string(l)) +
                                   " (" + m.laws[l]->name() + ")";
          if (h.interfaces.find(name) == std::string::npos)
            h.interfaces += (h.interfaces.empty() ? "" : ", ") + name;
        }
    const auto &failure = solver.failure_times();
    auto        failed  = [&](const std::size_t p) { return p < failure.size() && failure[p] >= 0; };
    if (!split)
      {
        for (unsigned k = m.node_point_offset[h.node]; k < m.node_point_offset[h.node + 1]; ++k)
          h.failed += failed(std::size_t(std::abs(m.node_point_signed[k]) - 1)) ? 1 : 0;
        return h;
      }
    unsigned long long counts[2] = {h.points, 0};
    MPI_Bcast(counts, 1, MPI_UNSIGNED_LONG_LONG, owner, comm);
    keys.resize(counts[0]);
    MPI_Bcast(keys.data(), int(keys.size()), MPI_UINT64_T, owner, comm);
    for (std::size_t p = 0; p < m.owned_points; ++p)
      if (failed(p) && std::find(keys.begin(), keys.end(), m.point_key[p]) != keys.end())
        ++counts[1];
    MPI_Allreduce(MPI_IN_PLACE, &counts[1], 1, MPI_UNSIGNED_LONG_LONG, MPI_SUM, comm);
    h.points = counts[0], h.failed = counts[1];
    int length = int(h.interfaces.size());
    MPI_Bcast(&length, 1, MPI_INT, owner, comm);
    h.interfaces.resize(std::size_t(length));
    MPI_Bcast(h.interfaces.data(), length, MPI_CHAR, owner, comm);
    return h;
  }

  NonFiniteSpot locate_non_finite(const model::Model &m, const ExplicitSolver &solver)
  {
    const bool        split = m.partitioned && solver.ranks().parallel();
    const MPI_Comm    comm  = solver_communicator();
    const std::size_t nodes = split ? m.owned_nodes : m.n_nodes;
    const auto       &u = solver.displacement(), &v = solver.velocity();
    NonFiniteSpot     s;
    double            box[4] = {1e300, 1e300, 1e300, 1e300}; // x0, y0, -x1, -y1 (all minima)
    std::uint64_t     first  = std::uint64_t(-1);
    int               what   = 0; // 1: displacement, 2: velocity (of the first)
    for (std::size_t n = 0; n < nodes; ++n)
      {
        const bool bad_u = !std::isfinite(u[2 * n]) || !std::isfinite(u[2 * n + 1]);
        const bool bad_v = !std::isfinite(v[2 * n]) || !std::isfinite(v[2 * n + 1]);
        if (!bad_u && !bad_v)
          continue;
        ++s.nodes;
        const double x = m.reference_position[2 * n], y = m.reference_position[2 * n + 1];
        box[0] = std::min(box[0], x), box[1] = std::min(box[1], y);
        box[2] = std::min(box[2], -x), box[3] = std::min(box[3], -y);
        const std::uint64_t vertex = m.node_vertex[n];
        if (vertex < first)
          first = vertex, what = bad_u ? 1 : 2, s.first[0] = x, s.first[1] = y;
      }
    std::vector<unsigned char> bad_law(m.laws.size(), 0);
    const std::size_t          points = split ? m.owned_points : m.n_interface_points;
    for (std::size_t p = 0; p < points; ++p)
      {
        const auto h  = solver.history(p);
        bool       ok = std::isfinite(h.dissipated);
        for (const double f : h.field)
          ok = ok && std::isfinite(f);
        if (!ok)
          ++s.points, bad_law[m.point_law[p]] = 1;
      }
    if (split)
      {
        unsigned long long counts[2] = {s.nodes, s.points};
        MPI_Allreduce(MPI_IN_PLACE, counts, 2, MPI_UNSIGNED_LONG_LONG, MPI_SUM, comm);
        s.nodes = counts[0], s.points = counts[1];
        MPI_Allreduce(MPI_IN_PLACE, box, 4, MPI_DOUBLE, MPI_MIN, comm);
        MPI_Allreduce(MPI_IN_PLACE, bad_law.data(), int(bad_law.size()), MPI_UNSIGNED_CHAR, MPI_MAX, comm);
        std::uint64_t lowest = first;
        MPI_Allreduce(MPI_IN_PLACE, &lowest, 1, MPI_UINT64_T, MPI_MIN, comm);
        int rank = 0, owner = 0;
        MPI_Comm_rank(comm, &rank);
        owner = lowest == first && first != std::uint64_t(-1) ? rank : 1 << 30;
        MPI_Allreduce(MPI_IN_PLACE, &owner, 1, MPI_INT, MPI_MIN, comm);
        if (owner < (1 << 30))
          {
            double sent[3] = {s.first[0], s.first[1], double(what)};
            MPI_Bcast(sent, 3, MPI_DOUBLE, owner, comm);
            s.first[0] = sent[0], s.first[1] = sent[1], what = int(sent[2]);
          }
        first = lowest;
      }
    if (s.nodes > 0)
      {
        s.box[0] = box[0], s.box[1] = box[1], s.box[2] = -box[2], s.box[3] = -box[3];
        s.first_vertex = first;
        s.quantity     = what == 1 ? "displacement" : "velocity";
      }
    for (std::size_t l = 0; l < bad_law.size(); ++l)
      if (bad_law[l])
        s.interfaces += (s.interfaces.empty() ? "" : ", ") +
                        (l < m.law_names.size() ? m.law_names[l] : std::to_string(l)) + " (" +
                        m.laws[l]->name() + ")";
    return s;
  }

  std::string NonFiniteSpot::describe() const
  {
    if (nodes == 0 && points == 0)
      return "no node and no interface point holds a non-finite value (the energies' sums "
             "overflowed)";
    char buf[640];
    int  at = 0;
    if (nodes > 0)
      at = std::snprintf(buf, sizeof buf,
                         "%zu nodes hold non-finite values, within x %.6g..%.6g m, y %.6g..%.6g m "
                         "of the reference mesh (the first: the %s of the node at mesh vertex index %llu, "
                         "(%.6g, %.6g) m)",
                         nodes, box[0], box[2], box[1], box[3], quantity.c_str(),
                         (unsigned long long)first_vertex, first[0], first[1]);
    else
      at = std::snprintf(buf, sizeof buf, "no node holds a non-finite value");
    if (points > 0)
      std::snprintf(buf + at, sizeof buf - std::size_t(at), "; %zu interface points hold non-finite history, on %s",
                    points, interfaces.c_str());
    return buf;
  }

  std::string KineticHotSpot::describe() const
  {
    if (!(total > 0))
      return "no kinetic energy";
    char buf[512];
    std::snprintf(buf, sizeof buf,
                  "the fastest node (%.3g m/s) is at (%.6g, %.6g) m, and %.0f %% of the kinetic "
                  "energy (%.3g J) lies within five mean edges of it; its %zu interface points%s%s: "
                  "%zu failed",
                  speed, x, y, 100 * share, total, points, interfaces.empty() ? "" : " on ",
                  interfaces.c_str(), failed);
    return buf;
  }
} // namespace cfm::dynamics
