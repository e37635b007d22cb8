// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// A mesh distributed over MPI ranks through deal.II (issue 11 items 1-2): the
// triangles as a deal.II Triangulation<2> (material id = physical surface tag,
// boundary id = physical curve tag of an outer edge), partitioned by METIS
// (GridTools::partition_triangulation) and handed out as a
// parallel::fullydistributed::Triangulation<2> (TriangulationDescription), so
// that no rank keeps more than its part and one ghost layer. This header holds
// no deal.II type: what a rank gets is plain arrays of global cell indices.
#pragma once

#include <cfm/mesh/mesh.h>

#include <mpi.h>

#include <cstddef>
#include <memory>
#include <vector>

namespace cfm::mesh
{
  /// This rank's part of a distributed mesh.
  struct LocalPart
  {
    unsigned              rank = 0, n_ranks = 1;
    std::size_t           global_cells = 0;
    /// Global indices (into Mesh::triangles) of the cells this rank owns, ascending.
    std::vector<unsigned> owned_cells;
    /// The ghost layer (deal.II's: cells of other ranks that share a vertex with an
    /// owned one), ascending, and the rank owning each.
    std::vector<unsigned> ghost_cells, ghost_owner;
    /// Active cells of this rank's deal.II triangulation (owned + ghost + any
    /// artificial ones the description carries): what its memory holds.
    std::size_t           local_cells = 0;
    /// Material ids as this rank's triangulation holds them, per owned cell.
    std::vector<int>      owned_material;
  };

  /// The METIS partition of the mesh's cells into n_parts (cell -> part), from
  /// deal.II's GridTools::partition_triangulation; cell_weights (per triangle,
  /// empty: all alike) is what each part's sum balances.
  std::vector<unsigned> metis_partition(const Mesh &mesh, unsigned n_parts,
                                        const std::vector<unsigned> &cell_weights = {});

  /// The face graph of a mesh's cells (two cells joined where they share an
  /// edge), built once and partitioned by METIS (deal.II's SparsityTools) for as
  /// many part counts as asked: what the projected scaling reads
  /// (doc/performance.md "Scaling").
  class CellGraph
  {
  public:
    explicit CellGraph(const Mesh &mesh);
    ~CellGraph();
    std::size_t cells() const;
    /// cell -> part, METIS's partition of the face graph (deal.II calls its
    /// recursive bisection for up to 8 parts, k-way above).
    std::vector<unsigned> partition(unsigned n_parts) const;

    /// What a partition costs each part per step, from its cut faces: with one
    /// owner per interface point, each cut face (two points) sends the other
    /// side's two face nodes' displacements one way and its two points' forces on
    /// them the other (4 doubles each way).
    struct Statistics
    {
      unsigned    parts         = 0;
      std::size_t largest_part  = 0, smallest_part = 0; ///< cells
      std::size_t most_cut      = 0;                    ///< cut faces of the worst part
      double      mean_cut      = 0;
      unsigned    most_neighbours = 0;                  ///< parts it exchanges with
      double      mean_neighbours = 0;
      double      total_cut       = 0;                  ///< cut faces over the mesh
    };
    Statistics statistics(const std::vector<unsigned> &part, unsigned n_parts) const;

  private:
    struct Impl;
    std::unique_ptr<Impl> impl;
  };

  /// Distributes the mesh over the ranks of comm: every rank passes the same mesh
  /// (read on each, as today) and gets its part through a fully distributed
  /// triangulation built from a METIS partition. (The serial triangulation is
  /// built on each group's first rank: with group_size = 1 on every rank, so the
  /// peak memory is the whole mesh's; only what a rank keeps is its part.) group_size: ranks per group of
  /// which only the first builds the serial triangulation (deal.II's
  /// create_description_from_triangulation_in_groups); 1 = every rank its own.
  /// cell_weights: per triangle, the cost METIS balances (empty: all alike;
  /// model::partition_weights gives a model's).
  LocalPart distribute(const Mesh &mesh, MPI_Comm comm, unsigned group_size = 1,
                       const std::vector<unsigned> &cell_weights = {});

  /// The mesh handed out in pieces (issue 11 item 1): rank 0 alone holds the whole
  /// mesh (`whole`, nullptr on the other ranks) and alone builds the serial
  /// triangulation and METIS's partition (cell_weights: rank 0's, per triangle);
  /// deal.II's fully distributed triangulation decides each rank's cells and ghost
  /// layer; each rank then receives from rank 0 the piece of those cells
  /// (mesh::scatter_piece). No other rank ever holds the whole mesh. Collective.
  MeshPiece distribute_mesh(const Mesh *whole, MPI_Comm comm,
                            const std::vector<unsigned> &cell_weights = {});
} // namespace cfm::mesh
