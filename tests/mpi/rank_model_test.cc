// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// The per-rank model (issue 11 item 2), run on 1, 2 and 4 ranks, against the
// whole model built on every rank: a breakable square beside an elastic strip
// (breakable nodes per cell, elastic nodes shared, interfaces between them).
//  - Ownership: the ranks' owned cells, nodes and points are the whole model's,
//    each once; each owned node has the whole model's position and (complete)
//    mass, each owned point its nodes, normal, area and law, side A included.
//  - Memory: a rank's model, ghosts included, holds no more than 0.3 + 0.7/ranks
//    of the whole model's cells and points (the bound).
//  - Exchanges: after the displacement exchange every ghost node holds its
//    owner's value, after the point-force exchange every ghost point its owner's
//    forces; the partial-force exchange adds every ghost entry to its owner once.
//  - The stable step: the ranks' least bound is the whole model's.
// Usage: mpirun -np N rank_model_test
#include <cfm/dynamics/parallel.h>
#include <cfm/mesh/distributed.h>
#include <cfm/model/distributed_model.h>
#include <cfm/mesh/mesh.h>
#include <cfm/model/model.h>

#include "../support/run_helpers.h"
#include "mpi_checks.h"
#include "two_regions_mesh.h"

#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <numeric>
#include <string>
#include <vector>

using namespace cfm;

namespace
{
  using test::check;
  int rank = 0;

  /// A value that identifies a key (for the exchanges): exact in a double.
  double tag(const std::uint64_t key, const int k) { return double(key % 1000003) * 8 + k; }
} // namespace

int main(int argc, char **argv)
{
  MPI_Init(&argc, &argv);
  int size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  {
    const auto mesh = test::two_regions_mesh(0.04);

    const auto spec = test::two_regions_spec();

    const auto whole = model::build_model(mesh, spec);
    // As a run builds it: the mesh on rank 0 alone, each rank its piece.
    auto m = model::build_part(rank == 0 ? &mesh : nullptr, spec, MPI_COMM_WORLD);

    // Ownership: every item once over the ranks.
    unsigned long long owned[3] = {m.owned_cells, m.owned_nodes, m.owned_points};
    MPI_Allreduce(MPI_IN_PLACE, owned, 3, MPI_UNSIGNED_LONG_LONG, MPI_SUM, MPI_COMM_WORLD);
    check(owned[0] == whole.n_cells, "owned cells " + std::to_string(owned[0]) + " of " +
                                       std::to_string(whole.n_cells));
    check(owned[1] == whole.n_nodes, "owned nodes " + std::to_string(owned[1]) + " of " +
                                       std::to_string(whole.n_nodes));
    check(owned[2] == whole.n_interface_points, "owned points " + std::to_string(owned[2]) +
                                                  " of " + std::to_string(whole.n_interface_points));
    check(m.total_cells == whole.n_cells && m.total_points == whole.n_interface_points, "totals");

    // The whole model's nodes and points by key (the whole model built as a part
    // that owns everything: the same numbering, with keys).
    std::vector<unsigned> every(mesh.triangles.size());
    std::iota(every.begin(), every.end(), 0u);
    const auto keyed =
      model::build_model(mesh::cut_piece(mesh, mesh::summarize(mesh), every, {}, {}, 0), spec);
    check(keyed.n_nodes == whole.n_nodes && keyed.n_interface_points == whole.n_interface_points &&
            keyed.cell_nodes == whole.cell_nodes && keyed.point_nodes == whole.point_nodes,
          "a part that owns every cell is the whole model");
    std::map<std::uint64_t, unsigned> node_of, point_of;
    for (unsigned n = 0; n < keyed.n_nodes; ++n)
      node_of[keyed.node_key[n]] = n;
    for (unsigned q = 0; q < keyed.n_interface_points; ++q)
      point_of[keyed.point_key[q]] = q;
    for (std::size_t n = 0; n < m.owned_nodes + m.ghost_nodes; ++n)
      {
        const auto it = node_of.find(m.node_key[n]);
        if (it == node_of.end())
          {
            check(false, "node key " + std::to_string(m.node_key[n]) + " is no node of the whole model");
            continue;
          }
        const unsigned w = it->second;
        check(m.reference_position[2 * n] == whole.reference_position[2 * w] &&
                m.reference_position[2 * n + 1] == whole.reference_position[2 * w + 1],
              "node position");
        // An owned node's mass is complete (every cell at it is local); summed in
        // another order where elastic cells of two ranks meet.
        if (n < m.owned_nodes)
          check(std::abs(m.mass[n] - whole.mass[w]) <= 1e-14 * whole.mass[w],
                "owned node mass " + std::to_string(m.mass[n]) + " against " +
                  std::to_string(whole.mass[w]));
      }
    for (std::size_t q = 0; q < m.n_interface_points; ++q)
      {
        const auto it = point_of.find(m.point_key[q]);
        if (it == point_of.end())
          {
            check(false, "point key is no point of the whole model");
            continue;
          }
        const unsigned w = it->second;
        check(m.node_key[m.point_nodes[2 * q]] == keyed.node_key[keyed.point_nodes[2 * w]] &&
                m.node_key[m.point_nodes[2 * q + 1]] == keyed.node_key[keyed.point_nodes[2 * w + 1]],
              "point " + std::to_string(q) + ": side A or B differs from the whole model's");
        check(m.point_normal[2 * q] == whole.point_normal[2 * w] &&
                m.point_normal[2 * q + 1] == whole.point_normal[2 * w + 1] &&
                m.point_area[q] == whole.point_area[w] && m.point_law[q] == whole.point_law[w],
              "point normal, area or law");
        // A point this rank computes reads owned or ghost nodes only; another's
        // (kept for the forces its owned nodes gather) may end on a node that
        // only completes a ghost cell: the edge's other end.
        const std::size_t readable = m.owned_nodes + m.ghost_nodes;
        const bool        a_read = m.point_nodes[2 * q] < readable, b_read = m.point_nodes[2 * q + 1] < readable;
        if (q < m.owned_points)
          check(a_read && b_read, "an owned point reads a node that is neither owned nor a ghost");
      }

    // Memory: the part, ghosts included, against the whole model.
    const double bound = size == 1 ? 1.0 : 0.3 + 0.7 / size;
    const double share = double(m.n_cells + m.n_interface_points) /
                         double(whole.n_cells + whole.n_interface_points);
    check(share <= bound, "the rank's model holds " + std::to_string(share) +
                            " of the cells and points, above " + std::to_string(bound));

    // Exchanges.
    const auto partition = dynamics::make_partition(m);
    std::vector<double> u(2 * m.n_nodes, -1.0), pf(4 * (m.n_interface_points + 1), -1.0);
    for (std::size_t n = 0; n < m.owned_nodes; ++n)
      for (int d = 0; d < 2; ++d)
        u[2 * n + d] = tag(m.node_key[n], d);
    partition.displacement.run(u, false);
    for (std::size_t n = m.owned_nodes; n < m.owned_nodes + m.ghost_nodes; ++n)
      check(u[2 * n] == tag(m.node_key[n], 0) && u[2 * n + 1] == tag(m.node_key[n], 1),
            "ghost node " + std::to_string(n) + " did not receive its owner's displacement");
    for (std::size_t q = 0; q < m.owned_points; ++q)
      for (int k = 0; k < 4; ++k)
        pf[4 * q + k] = tag(m.point_key[q], k);
    partition.point_force.run(pf, false);
    for (std::size_t q = m.owned_points; q < m.n_interface_points; ++q)
      for (int k = 0; k < 4; ++k)
        check(pf[4 * q + k] == tag(m.point_key[q], k),
              "ghost point " + std::to_string(q) + " did not receive its owner's forces");
    // Partial forces: every elastic ghost node of an owned cell sends 1; its
    // owner must end with 1 per rank that sent, i.e. the total is conserved.
    std::vector<double> f(2 * m.n_nodes, 0.0);
    std::vector<char>   sends(m.n_nodes, 0);
    for (std::size_t c = 0; c < m.owned_cells; ++c)
      if (!m.cell_private_nodes[c])
        for (int j = 0; j < 3; ++j)
          if (m.cell_nodes[3 * c + j] >= m.owned_nodes)
            sends[m.cell_nodes[3 * c + j]] = 1;
    double sent = 0;
    for (std::size_t n = 0; n < m.n_nodes; ++n)
      if (sends[n])
        f[2 * n] = 1, f[2 * n + 1] = 2, sent += 1;
    partition.shared_force.run(f, true);
    double received = 0;
    for (std::size_t n = 0; n < m.owned_nodes; ++n)
      {
        check(f[2 * n + 1] == 2 * f[2 * n], "partial force components");
        received += f[2 * n];
      }
    double totals[2] = {sent, received};
    MPI_Allreduce(MPI_IN_PLACE, totals, 2, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
    check(totals[0] == totals[1], "partial forces: " + std::to_string(totals[0]) + " sent, " +
                                    std::to_string(totals[1]) + " received");
    if (size >= 4) // (with fewer parts METIS may keep the strip whole)
      check(totals[0] > 0, "no elastic node on a partition boundary: the test is void");

    // The stable step.
    double dt = model::stable_time_step(m);
    MPI_Allreduce(MPI_IN_PLACE, &dt, 1, MPI_DOUBLE, MPI_MIN, MPI_COMM_WORLD);
    const double dt_whole = model::stable_time_step(whole);
    check(std::abs(dt - dt_whole) <= 1e-14 * dt_whole,
          "stable step " + std::to_string(dt) + " against " + std::to_string(dt_whole));

    for (int r = 0; r < size; ++r)
      {
        if (r == rank)
          std::printf("rank %d of %d: %zu of %zu cells owned (%zu with ghosts), %zu + %zu "
                      "nodes, %zu of %zu points owned (%zu local): %.3f of the whole model "
                      "(bound %.3f); halo %zu + %zu values in\n",
                      rank, size, m.owned_cells, whole.n_cells, m.n_cells, m.owned_nodes,
                      m.ghost_nodes, m.owned_points, whole.n_interface_points,
                      m.n_interface_points, share, bound,
                      partition.displacement.halo ? partition.displacement.halo->ghost_values() : 0,
                      partition.point_force.halo ? partition.point_force.halo->ghost_values() : 0);
        std::fflush(stdout);
        MPI_Barrier(MPI_COMM_WORLD);
      }
  }
  return test::finish_checks();
}
