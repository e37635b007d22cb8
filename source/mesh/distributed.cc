// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// The mesh as a deal.II triangulation, partitioned by METIS and distributed
// (include/cfm/mesh/distributed.h). One deal.II translation unit.
#include <cfm/mesh/distributed.h>

#include <deal.II/base/mpi.h>
#include <deal.II/distributed/fully_distributed_tria.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/grid/tria.h>
#include <deal.II/grid/tria_description.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/sparsity_pattern.h>
#include <deal.II/lac/sparsity_tools.h>

#include <algorithm>
#include <map>
#include <numeric>
#include <set>

namespace cfm::mesh
{
  namespace
  {
    using namespace dealii;

    /// The mesh's triangles as a serial deal.II triangulation, cell c of the mesh
    /// its coarse cell c (create_triangulation keeps the order of simplex cells).
    void make_triangulation(const Mesh &mesh, Triangulation<2> &tria)
    {
      std::vector<Point<2>> vertices(mesh.vertices.size());
      for (std::size_t v = 0; v < vertices.size(); ++v)
        vertices[v] = Point<2>(mesh.vertices[v][0], mesh.vertices[v][1]);
      std::vector<CellData<2>> cells(mesh.triangles.size(), CellData<2>(3));
      for (std::size_t c = 0; c < cells.size(); ++c)
        {
          for (unsigned k = 0; k < 3; ++k)
            cells[c].vertices[k] = mesh.triangles[c][k];
          cells[c].material_id = types::material_id(mesh.cell_region[c]);
        }
      // Outer edges carry their (first) physical curve as boundary id; deal.II
      // keeps none on interior faces, and cfm's conditions use the mesh's own
      // boundary lists, where an edge may be in several groups.
      std::map<std::pair<unsigned, unsigned>, unsigned> faces_on; // edge -> triangles on it
      for (const auto &t : mesh.triangles)
        for (unsigned k = 0; k < 3; ++k)
          ++faces_on[std::minmax(t[k], t[(k + 1) % 3])];
      SubCellData boundary;
      std::map<std::pair<unsigned, unsigned>, bool> given;
      for (const auto &e : mesh.boundary_edges)
        {
          const auto key = std::minmax(e.vertex[0], e.vertex[1]);
          const auto it  = faces_on.find(key);
          if (it == faces_on.end() || it->second != 1 || given[key])
            continue;
          given[key] = true;
          CellData<1> line(2);
          line.vertices[0] = e.vertex[0], line.vertices[1] = e.vertex[1];
          line.boundary_id = types::boundary_id(e.physical_tag);
          boundary.boundary_lines.push_back(line);
        }
      tria.create_triangulation(vertices, cells, boundary);
    }
  } // namespace

  std::vector<unsigned> metis_partition(const Mesh &mesh, const unsigned n_parts,
                                        const std::vector<unsigned> &cell_weights)
  {
    Triangulation<2> tria;
    make_triangulation(mesh, tria);
    GridTools::partition_triangulation(n_parts, cell_weights, tria,
                                       SparsityTools::Partitioner::metis);
    std::vector<unsigned> part(mesh.triangles.size());
    for (const auto &cell : tria.active_cell_iterators())
      part[cell->index()] = cell->subdomain_id();
    return part;
  }

  struct CellGraph::Impl
  {
    std::vector<std::pair<unsigned, unsigned>> faces; ///< the two cells of each inner edge
    SparsityPattern                            graph;
    std::size_t                                n_cells = 0;
  };

  CellGraph::CellGraph(const Mesh &mesh) : impl(std::make_unique<Impl>())
  {
    impl->n_cells = mesh.triangles.size();
    DynamicSparsityPattern dsp(impl->n_cells, impl->n_cells);
    for (const auto &e : edges(mesh))
      if (e.cell[1] != invalid)
        {
          impl->faces.emplace_back(e.cell[0], e.cell[1]);
          dsp.add(e.cell[0], e.cell[1]);
          dsp.add(e.cell[1], e.cell[0]);
        }
    impl->graph.copy_from(dsp);
  }

  CellGraph::~CellGraph() = default;

  std::size_t CellGraph::cells() const { return impl->n_cells; }

  std::vector<unsigned> CellGraph::partition(const unsigned n_parts) const
  {
    std::vector<unsigned> part(impl->n_cells, 0);
    if (n_parts > 1)
      SparsityTools::partition(impl->graph, n_parts, part, SparsityTools::Partitioner::metis);
    return part;
  }

  CellGraph::Statistics CellGraph::statistics(const std::vector<unsigned> &part,
                                              const unsigned n_parts) const
  {
    Statistics s;
    s.parts = n_parts;
    std::vector<std::size_t>        cells(n_parts, 0), cut(n_parts, 0);
    std::vector<std::set<unsigned>> neighbours(n_parts);
    for (const unsigned p : part)
      ++cells[p];
    for (const auto &[a, b] : impl->faces)
      if (part[a] != part[b])
        {
          ++cut[part[a]], ++cut[part[b]];
          neighbours[part[a]].insert(part[b]);
          neighbours[part[b]].insert(part[a]);
          s.total_cut += 1;
        }
    s.largest_part  = *std::max_element(cells.begin(), cells.end());
    s.smallest_part = *std::min_element(cells.begin(), cells.end());
    s.most_cut      = *std::max_element(cut.begin(), cut.end());
    s.mean_cut      = 2 * s.total_cut / n_parts;
    for (const auto &n : neighbours)
      {
        s.most_neighbours = std::max(s.most_neighbours, unsigned(n.size()));
        s.mean_neighbours += double(n.size()) / n_parts;
      }
    return s;
  }

  namespace
  {
    /// distribute(), where only the first rank of each group needs the mesh.
    LocalPart distribute_from(const Mesh *mesh, const MPI_Comm comm, const unsigned group_size,
                              const std::vector<unsigned> &cell_weights)
  {
    const unsigned n_ranks = Utilities::MPI::n_mpi_processes(comm);
    if (mesh && !cell_weights.empty() && cell_weights.size() != mesh->triangles.size())
      throw MeshError("distribute: " + std::to_string(cell_weights.size()) + " cell weights for " +
                      std::to_string(mesh->triangles.size()) + " triangles");
    const auto description =
      TriangulationDescription::Utilities::create_description_from_triangulation_in_groups<2, 2>(
        [&](Triangulation<2> &tria) {
          if (!mesh)
            throw MeshError("distribute: a group's first rank holds no mesh");
          make_triangulation(*mesh, tria);
        },
        [&](Triangulation<2> &tria, const MPI_Comm, const unsigned) {
          GridTools::partition_triangulation(n_ranks, cell_weights, tria,
                                             SparsityTools::Partitioner::metis);
        },
        comm, int(std::max(1u, group_size)));
    parallel::fullydistributed::Triangulation<2> tria(comm);
    tria.create_triangulation(description);

    LocalPart part;
    part.rank         = Utilities::MPI::this_mpi_process(comm);
    part.n_ranks      = n_ranks;
    part.global_cells = tria.n_global_active_cells();
    std::vector<std::pair<unsigned, int>>      owned;
    std::vector<std::pair<unsigned, unsigned>> ghosts;
    for (const auto &cell : tria.active_cell_iterators())
      {
        ++part.local_cells;
        const auto global = unsigned(cell->id().get_coarse_cell_id());
        if (cell->is_locally_owned())
          owned.emplace_back(global, int(cell->material_id()));
        else if (cell->is_ghost())
          ghosts.emplace_back(global, cell->subdomain_id());
      }
    std::sort(owned.begin(), owned.end());
    std::sort(ghosts.begin(), ghosts.end());
    for (const auto &[c, material] : owned)
      part.owned_cells.push_back(c), part.owned_material.push_back(material);
    for (const auto &[c, owner] : ghosts)
      part.ghost_cells.push_back(c), part.ghost_owner.push_back(owner);
    return part;
  }
  } // namespace

  LocalPart distribute(const Mesh &mesh, const MPI_Comm comm, const unsigned group_size,
                       const std::vector<unsigned> &cell_weights)
  {
    return distribute_from(&mesh, comm, group_size, cell_weights);
  }

  MeshPiece distribute_mesh(const Mesh *whole, const MPI_Comm comm,
                            const std::vector<unsigned> &cell_weights)
  {
    const unsigned n_ranks = Utilities::MPI::n_mpi_processes(comm);
    const auto     part    = distribute_from(whole, comm, n_ranks, cell_weights);
    return scatter_piece(whole, part.owned_cells, part.ghost_cells, part.ghost_owner, &comm);
  }
} // namespace cfm::mesh
