// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// The mesh distributed through deal.II (issue 11 items 1-2), run on 1, 2 and 4
// ranks: the owned cells of all ranks are every cell once, with their regions;
// the ghost layer is exactly the other ranks' cells that share a vertex with an
// owned one, each with its owner; the METIS parts are balanced; and no rank's
// triangulation holds more than 0.3 + 0.7 / ranks of the cells (the issue's
// memory bound). Prints the halo per rank. Usage: mpirun -np N distributed_mesh_test
#include <cfm/mesh/distributed.h>
#include <cfm/mesh/mesh.h>

#include "mpi_checks.h"
#include "two_regions_mesh.h"

#include <mpi.h>

#include <algorithm>
#include <cstdio>
#include <set>
#include <string>
#include <vector>

using namespace cfm;
using test::check;


int main(int argc, char **argv)
{
  MPI_Init(&argc, &argv);
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  {
    // Two regions (a square and the strip beside it) on an unstructured mesh of
    // ~5,000 triangles.
    const auto mesh = test::two_regions_mesh(0.025);
    const std::size_t n = mesh.triangles.size();

    const auto part = mesh::distribute(mesh, MPI_COMM_WORLD);
    check(part.global_cells == n, "global cells " + std::to_string(part.global_cells));
    check(std::is_sorted(part.owned_cells.begin(), part.owned_cells.end()), "owned sorted");
    for (std::size_t k = 0; k < part.owned_cells.size(); ++k)
      check(part.owned_material[k] == mesh.cell_region[part.owned_cells[k]],
            "cell " + std::to_string(part.owned_cells[k]) + " has material " +
              std::to_string(part.owned_material[k]));

    // Every cell owned by exactly one rank: gather the owners.
    std::vector<int> owner(n, -1), mine(n, -1), count(n, 0), one(n, 0);
    for (const unsigned c : part.owned_cells)
      mine[c] = rank, one[c] = 1;
    MPI_Allreduce(mine.data(), owner.data(), int(n), MPI_INT, MPI_MAX, MPI_COMM_WORLD);
    MPI_Allreduce(one.data(), count.data(), int(n), MPI_INT, MPI_SUM, MPI_COMM_WORLD);
    check(std::all_of(count.begin(), count.end(), [](int k) { return k == 1; }),
          "a cell is owned by no rank or by two");

    // The ghost layer: the other ranks' cells sharing a vertex with an owned cell.
    std::vector<std::vector<unsigned>> cells_at(mesh.vertices.size());
    for (unsigned c = 0; c < n; ++c)
      for (const unsigned v : mesh.triangles[c])
        cells_at[v].push_back(c);
    std::set<unsigned> expected;
    for (const unsigned c : part.owned_cells)
      for (const unsigned v : mesh.triangles[c])
        for (const unsigned d : cells_at[v])
          if (owner[d] != rank)
            expected.insert(d);
    check(std::vector<unsigned>(expected.begin(), expected.end()) == part.ghost_cells,
          "ghost layer: " + std::to_string(part.ghost_cells.size()) + " cells, expected " +
            std::to_string(expected.size()));
    for (std::size_t k = 0; k < part.ghost_cells.size(); ++k)
      check(int(part.ghost_owner[k]) == owner[part.ghost_cells[k]], "ghost owner");

    // Balance (METIS's default tolerance is 3 %; 5 % here) and memory.
    const double share = double(part.owned_cells.size()) * size / n;
    check(share < 1.05 && share > 0.95, "owned share " + std::to_string(share));
    const double bound = size == 1 ? 1.0 : 0.3 + 0.7 / size;
    check(double(part.local_cells) <= bound * n,
          "the rank's triangulation holds " + std::to_string(part.local_cells) + " of " +
            std::to_string(n) + " cells, above " + std::to_string(bound));
    // The serial partition is the one the distribution used.
    if (size > 1)
      {
        const auto parts = mesh::metis_partition(mesh, unsigned(size));
        bool       same  = true;
        for (std::size_t c = 0; c < n; ++c)
          same = same && int(parts[c]) == owner[c];
        check(same, "metis_partition differs from the distributed owners");
      }
    // The pieces (mesh::distribute_mesh): rank 0 alone holds the mesh and sends
    // each rank the triangles of its part and ghost layer, with only the vertices
    // and curve lines they use; what arrives is the piece cut from the whole mesh
    // here (every rank of this test holds it), vertex for vertex.
    {
      const auto piece = mesh::distribute_mesh(rank == 0 ? &mesh : nullptr, MPI_COMM_WORLD);
      const auto summary = mesh::summarize(mesh);
      const auto expected =
        mesh::cut_piece(mesh, summary, part.owned_cells, part.ghost_cells, part.ghost_owner, unsigned(rank));
      check(piece.owned == part.owned_cells.size() && piece.triangle_id == expected.triangle_id &&
              piece.ghost_owner == part.ghost_owner && piece.rank == unsigned(rank),
            "the piece's triangles are its part and ghost layer");
      check(piece.vertex_id == expected.vertex_id && piece.mesh.vertices == expected.mesh.vertices &&
              piece.mesh.triangles == expected.mesh.triangles &&
              piece.mesh.cell_region == expected.mesh.cell_region,
            "the piece's vertices and triangles as cut from the whole mesh");
      bool lines = piece.mesh.boundary_edges.size() == expected.mesh.boundary_edges.size();
      for (std::size_t k = 0; lines && k < piece.mesh.boundary_edges.size(); ++k)
        lines = piece.mesh.boundary_edges[k].vertex[0] == expected.mesh.boundary_edges[k].vertex[0] &&
                piece.mesh.boundary_edges[k].vertex[1] == expected.mesh.boundary_edges[k].vertex[1] &&
                piece.mesh.boundary_edges[k].physical_tag == expected.mesh.boundary_edges[k].physical_tag;
      check(lines, "the piece's curve lines");
      // (The source is rank 0's file: each rank of this test meshes in its own directory.)
      check(piece.mesh.surface_tags == mesh.surface_tags && piece.mesh.curve_tags == mesh.curve_tags,
            "the piece's names");
      check(piece.whole.cells == n && piece.whole.box == summary.box &&
              piece.whole.bodies == summary.bodies && piece.whole.touching == summary.touching &&
              piece.whole.adjoining == summary.adjoining &&
              piece.whole.surface_tags_used == summary.surface_tags_used,
            "the piece's summary of the whole mesh");
      // Each vertex of a piece is one of its triangles' (the piece holds no more).
      std::vector<char> used(piece.mesh.vertices.size(), 0);
      for (const auto &t : piece.mesh.triangles)
        for (const unsigned v : t)
          used[v] = 1;
      check(std::all_of(used.begin(), used.end(), [](char u) { return u == 1; }),
            "a piece's vertex no triangle of it uses");
      if (size > 1)
        check(double(piece.mesh.vertices.size()) <= bound * double(mesh.vertices.size()),
              "the piece holds " + std::to_string(piece.mesh.vertices.size()) + " of " +
                std::to_string(mesh.vertices.size()) + " vertices");
      // The whole mesh's summary: two regions sharing a boundary (one pair touching
      // and adjoining, each region adjoining itself), one body.
      check(summary.bodies == 1 && summary.surface_tags_used.size() == 2 &&
              summary.touching.size() == 1 && summary.adjoining.size() == 3 && summary.stray_curve == 0,
            "summary of the two-region mesh: " + std::to_string(summary.bodies) + " bodies, " +
              std::to_string(summary.touching.size()) + " touching, " +
              std::to_string(summary.adjoining.size()) + " adjoining pairs");
    }
    for (int r = 0; r < size; ++r)
      {
        if (r == rank)
          std::printf("rank %d of %d: %zu of %zu cells owned, %zu ghosts, %zu in its "
                      "triangulation (%.3f of the mesh; bound %.3f)\n",
                      rank, size, part.owned_cells.size(), n, part.ghost_cells.size(),
                      part.local_cells, double(part.local_cells) / n, bound);
        std::fflush(stdout);
        MPI_Barrier(MPI_COMM_WORLD);
      }
  }
  return test::finish_checks();
}
