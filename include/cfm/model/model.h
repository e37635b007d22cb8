// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// The assembled model as flat arrays: what the time loop reads (architecture.md).
#pragma once

#include <cfm/laws/law.h>
#include <cfm/laws/rate_step_check.h>
#include <cfm/mesh/mesh.h>

#include <cstdint>
#include <string>
#include <vector>

namespace cfm::model
{
  enum class RegionType
  {
    breakable, ///< per-cell nodes, a CFM interface on every edge
    elastic    ///< continuous elements, no interfaces inside
  };

  struct BulkMaterial
  {
    double youngs_modulus; ///< [Pa]
    double poissons_ratio; ///< [-]
    double density;        ///< [kg/m^3]
  };

  struct RegionSpec
  {
    std::string  name;
    RegionType   type;
    BulkMaterial material;
  };

  struct InterfaceMaterialSpec
  {
    std::string                     region_a, region_b; ///< unordered pair of region names
    std::shared_ptr<const laws::Law> law;
  };

  struct ModelSpec
  {
    std::vector<RegionSpec>            regions;
    std::vector<InterfaceMaterialSpec> interface_materials;
    std::vector<std::string>           precracked_curves; ///< interfaces on them start broken
    bool                               plane_strain = false;
    double                             thickness    = 1; ///< [m]
    /// Cell order in memory: along a Morton curve (default), or shuffled with a
    /// fixed seed (benchmarks only: shows what locality is worth).
    bool                               random_cell_order = false;
    /// Every lumped mass times this factor (>= 1): a quasi-static run's stable step
    /// grows by its square root. Inertia then acts as at sqrt(factor) x the loading
    /// speed; the run's kinetic energy shows whether that matters (doc/quasi-static.md).
    double                             mass_scaling = 1;
  };

  /// Thrown for a model that cannot be built; the message names what is wrong.
  struct ModelError : std::runtime_error
  {
    using std::runtime_error::runtime_error;
  };

  struct Model
  {
    // Nodes (2 dofs each, interleaved x,y).
    std::size_t         n_nodes = 0;
    std::vector<double> reference_position; ///< 2 per node [m]
    std::vector<double> mass;               ///< lumped, per node [kg]
    std::vector<double> inverse_mass;       ///< 1/mass, for the update
    std::vector<unsigned> node_vertex;      ///< mesh vertex of each node

    // Cells (CST): nodes, constant shape gradients, volume, elasticity.
    std::size_t           n_cells = 0;
    std::vector<unsigned> cell_nodes;     ///< 3 per cell
    std::vector<double>   cell_gradients; ///< 6 per cell: dN0..2/dx, dN0..2/dy [1/m]
    std::vector<double>   cell_volume;    ///< area * thickness [m^3]
    std::vector<double>   cell_elasticity;///< 3 per cell: C11, C12, C33 [Pa] (C22 = C11)
    std::vector<int>      cell_region;    ///< index into spec.regions
    std::vector<unsigned> cell_mesh_index;///< the mesh triangle of each cell
    /// 1 if the cell owns its three nodes (breakable region), 0 if they are shared
    /// with other cells (elastic region).
    std::vector<unsigned char> cell_private_nodes;
    std::vector<unsigned>      shared_nodes; ///< nodes of elastic cells, ascending

    // Interface points (nodal integration, weight L/2 * thickness).
    std::size_t           n_interface_points = 0;
    std::vector<unsigned> point_nodes;  ///< 2 per point: node on face A, node on face B
    std::vector<double>   point_normal; ///< 2 per point, unit normal from A to B
    std::vector<double>   point_area;   ///< tributary area [m^2]
    std::vector<unsigned> point_law;    ///< index into laws (the interface material)
    std::vector<std::shared_ptr<const laws::Law>> laws;
    std::vector<std::string>            law_names; ///< "<region>-<region>"
    /// 1 for a point that starts broken (a pre-cracked edge), else 0.
    std::vector<unsigned char>          initially_broken;

    /// Points are ordered by their first (lower) cell: those of cells [c0, c1) are
    /// [cell_point_begin[c0], cell_point_begin[c1]). n_cells + 1 entries.
    std::vector<std::size_t> cell_point_begin;

    /// node -> interface points it belongs to (CSR); sign +1 on face B, -1 on face A.
    std::vector<unsigned> node_point_offset;
    std::vector<int>      node_point_signed; ///< (point+1) * sign

    // Named boundaries: nodes on them and their edges (for tractions).
    struct Boundary
    {
      std::string           name;
      std::vector<unsigned> nodes;
      std::vector<unsigned> edge_nodes;  ///< 2 per boundary edge
    };
    std::vector<Boundary> boundaries;

    double thickness = 1;
    bool   plane_strain = false;
    double mass_scaling = 1; ///< the masses are the physical ones times this

    std::vector<RegionSpec> regions;

    // Ownership (issue 11). A model built from a mesh::MeshPiece is one MPI rank's part
    // of the mesh: cells [0, owned_cells), nodes [0, owned_nodes) and interface
    // points [0, owned_points) are this rank's to compute and advance; nodes
    // [owned_nodes, owned_nodes + ghost_nodes) are neighbours' that this rank reads
    // (their displacements arrive every step); the nodes after them only complete
    // ghost cells and are never read; points after owned_points are neighbours'
    // whose forces this rank's nodes gather. Ghost cells are kept for the masses and
    // the stable step of the owned nodes on the partition boundary (every cell at an
    // owned node is local) but never computed. A whole model owns everything.
    bool        partitioned  = false;
    unsigned    rank         = 0;
    std::size_t owned_cells  = 0, owned_nodes = 0, ghost_nodes = 0, owned_points = 0;
    /// Over all ranks (= n_cells, n_interface_points for a whole model; a part's
    /// are set by whoever distributed it, dynamics::count_over_ranks).
    std::size_t total_cells = 0, total_points = 0;
    /// Bodies of the whole mesh: its cells joined through shared vertices (a
    /// part's, from the whole mesh it was cut from; contact searches only where
    /// there are several, or released interfaces, or tools).
    std::size_t bodies = 0;
    /// Identities that do not depend on the partition (a whole model's too): a
    /// node of a breakable cell is (mesh triangle, corner), an elastic node (mesh
    /// vertex, group); a point is (its first cell's mesh triangle, edge, end).
    /// What the ranks agree on when they number nodes and points globally, and
    /// what a checkpoint's rows are keyed by (any rank count can read them).
    std::vector<std::uint64_t> node_key, point_key;
    std::vector<unsigned>      node_owner, point_owner; ///< rank (partitioned only)
    /// Per cell, its Morton key in the whole mesh's box: the whole model orders its
    /// cells by it, so any rank can tell which of two cells comes first there.
    std::vector<std::uint64_t> cell_curve_key;

    const Boundary &boundary(const std::string &name) const;
  };

  /// Per mesh triangle, what a step costs there, for the partition to balance:
  /// 4 in a breakable region (its CST, three nodes and about three interface
  /// points: 1.5 edges per cell), 1 in an elastic one (the CST and half a node).
  std::vector<unsigned> partition_weights(const mesh::Mesh &mesh, const ModelSpec &spec);

  /// Builds the model: cells sorted along a space-filling curve so that neighbours
  /// are near in memory, then nodes numbered in cell order. Of a piece: the model
  /// of that rank's cells and ghost layer only (owned cells first, each group in
  /// the curve's order of the whole mesh, so that side A of every interface and
  /// each cell's numbering are those of the whole model on any rank count).
  Model build_model(const mesh::Mesh &mesh, const ModelSpec &spec);
  /// The model of one rank's piece of a mesh (mesh::distribute_mesh): the same
  /// cells, nodes and points, with the same keys, as the whole model holds there.
  Model build_model(const mesh::MeshPiece &piece, const ModelSpec &spec);

  /// Stiffness of cell c, K_e = V B^T C B, dofs ordered (x0, y0, x1, y1, x2, y2).
  void cell_stiffness(const Model &model, std::size_t c, double K[6][6]);

  /// Rigorous stable step for central differences: dt = 2/sqrt(lambda_max(M^-1 K))
  /// with lambda_max bounded by Gershgorin row sums of M^-1 K, where K holds the
  /// bulk stiffness and, per interface point, max(k_t, k_s) on both dofs (which
  /// dominates the tangent of every branch of the law, see CfmLawParameters).
  /// A part bounds its owned nodes only: the least over the ranks is the whole
  /// model's (the solver reduces it).
  double stable_time_step(const Model &model);

  /// Per interface material (index into laws): where laws::check_rate_step drives
  /// its point, the node of the material's points with the smallest mass per unit
  /// interface area (every point on the node counted) and the bulk's Gershgorin
  /// stiffness per unit interface area there; {0, 0} for a material with no points.
  /// (A part: of its owned nodes; the lightest over the ranks is the whole model's.)
  std::vector<laws::RateCheckNode> rate_check_nodes(const Model &model);
  /// The force slot of a node_point_signed entry: 2 p + side (0: face A, 1:
  /// face B), where the solver keeps that face's interface force (laws/law.h).
  inline int force_slot(const int signed_point)
  {
    return signed_point > 0 ? 2 * (signed_point - 1) + 1 : 2 * (-signed_point - 1);
  }
} // namespace cfm::model
