// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// A 2-D triangle mesh with Gmsh physical groups, as plain arrays.
#pragma once

#include <array>
#include <map>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace cfm::mesh
{
  /// Thrown for a mesh that cannot be used; the message names the file and the fault.
  struct MeshError : std::runtime_error
  {
    using std::runtime_error::runtime_error;
  };

  struct BoundaryEdge
  {
    unsigned vertex[2];
    int      physical_tag;
  };

  struct Mesh
  {
    std::vector<std::array<double, 2>>   vertices;      ///< [m] after unit scaling
    std::vector<std::array<unsigned, 3>> triangles;     ///< counter-clockwise
    std::vector<int>                     cell_region;   ///< physical surface tag per triangle
    std::vector<BoundaryEdge>            boundary_edges;///< line elements of physical curves
    std::map<std::string, int>           surface_tags;  ///< physical surface name -> tag
    std::map<std::string, int>           curve_tags;    ///< physical curve name -> tag
    std::string                          source;        ///< file it was read from

    std::string surface_name(int tag) const;
    std::string curve_name(int tag) const;
  };

  /// What a rank's part of a mesh cannot see of the whole, computed where the whole
  /// mesh is (summarize) and handed to every part (issue 11 item 1): the model
  /// built from a part decides with it as the whole model does.
  struct MeshSummary
  {
    std::size_t cells = 0, vertices = 0;
    std::array<double, 4> box{};     ///< x_lo, y_lo, x_hi, y_hi [m]: the cell order's frame
    std::size_t           bodies = 0;///< cells joined through shared vertices
    /// Physical surface tags of the triangles, ascending.
    std::vector<int>                 surface_tags_used;
    /// Pairs (a < b) of surface tags whose triangles share a vertex, and pairs
    /// (a <= b) whose triangles share an edge, ascending.
    std::vector<std::array<int, 2>>  touching, adjoining;
    /// The first physical curve (its tag) with a line that is no triangle's edge;
    /// 0 if there is none.
    int                              stray_curve = 0;
  };
  MeshSummary summarize(const Mesh &mesh);

  /// One MPI rank's piece of a mesh: its triangles (those it owns first, then its
  /// ghost layer: the other ranks' triangles sharing a vertex with an owned one),
  /// only the vertices they use and the physical-curve lines between those, with
  /// the whole mesh's names and summary. Indices are the piece's; vertex_id and
  /// triangle_id give the whole mesh's.
  struct MeshPiece
  {
    Mesh                  mesh;
    std::vector<unsigned> vertex_id, triangle_id;
    std::size_t           owned = 0;   ///< triangles [0, owned) are this rank's
    std::vector<unsigned> ghost_owner; ///< the rank of each triangle after them
    unsigned              rank = 0;
    MeshSummary           whole;
  };

  /// The piece of `whole` made of the triangles `owned` and `ghost` (indices into
  /// it; ghost_owner: the rank of each ghost), as a rank would receive it.
  MeshPiece cut_piece(const Mesh &whole, const MeshSummary &summary,
                      const std::vector<unsigned> &owned, const std::vector<unsigned> &ghost,
                      const std::vector<unsigned> &ghost_owner, unsigned rank);

  /// On several ranks: this rank's piece, from rank 0, which alone holds the whole
  /// mesh (`whole`; nullptr on the others) and sends each rank the piece of the
  /// triangles it names (owned, ghost, ghost_owner: as mesh::distribute gives
  /// them), one rank at a time. Collective; comm: an MPI_Comm.
  MeshPiece scatter_piece(const Mesh *whole, const std::vector<unsigned> &owned,
                          const std::vector<unsigned> &ghost,
                          const std::vector<unsigned> &ghost_owner, const void *comm);

  /// Reads a Gmsh mesh file (what Gmsh reads: .msh 2.2 or 4.x, ASCII or binary)
  /// through the Gmsh API. Scales coordinates by length_unit (e.g. 1e-3 for mm).
  /// Triangles of a surface meshed clockwise are reordered; a triangle whose
  /// orientation disagrees with the rest of its surface, or of zero area, is an
  /// error, as are nodes off z = 0, two nodes at one place and elements other than
  /// 3-node triangles, 2-node lines and points. A curve in several physical groups
  /// gives its edges to each.
  Mesh read_gmsh(const std::string &filename, double length_unit);

  /// On several ranks: rank 0 reads the mesh (read_gmsh's checks and messages),
  /// the others receive it, so that the Gmsh API's transient (~10x the mesh's
  /// arrays) is held on one rank only. A failure on rank 0 is thrown on every
  /// rank with its message. comm: an MPI_Comm (kept out of this header's types).
  Mesh read_gmsh_on_root(const std::string &filename, double length_unit, const void *comm);
  /// The same, but the mesh stays on rank 0 (the others get an empty one): what
  /// mesh::distribute_mesh hands out in pieces.
  Mesh read_gmsh_root_only(const std::string &filename, double length_unit, const void *comm);

  /// Meshes a .geo file with the Gmsh API into cache_directory (reused while the
  /// .geo is unchanged) and returns the .msh path (ASCII 4.1).
  /// parameters: (name, value) pairs defined ahead of the .geo, as Gmsh's
  /// -setnumber does (a .geo reads them with DefineConstant[name = {default}]);
  /// they are part of the cache key.
  std::string mesh_geo_file(const std::string &geo_file, const std::string &cache_directory,
                            const std::vector<std::pair<std::string, double>> &parameters = {});

  struct MeshStatistics
  {
    std::size_t cells = 0, vertices = 0, edges = 0;
    double      edge_min = 0, edge_mean = 0, edge_max = 0; ///< [m]
    double      smallest_angle_deg = 0;
    double      area = 0; ///< [m^2]
  };
  MeshStatistics statistics(const Mesh &mesh);

  /// Undirected edges of the mesh with the one or two triangles on them.
  struct Edge
  {
    unsigned vertex[2];
    unsigned cell[2];       ///< cell[1] == invalid for a boundary edge
    unsigned local_edge[2]; ///< edge index j in cell: vertices j, (j+1)%3
  };
  constexpr unsigned invalid = static_cast<unsigned>(-1);
  std::vector<Edge> edges(const Mesh &mesh);

  /// How the edge directions of a mesh are distributed (issue 10): cracks between
  /// cells run along edges, so a mesh whose edges line up on a few directions
  /// steers its cracks onto them (Gmsh's Frontal-Delaunay: 0/60/120 deg).
  ///
  /// theta is the undirected edge angle in [0, 180). The figure is the largest of
  /// the even harmonics |<exp(i k theta)>|, k = 2, 4, 6, 8: 1 when every edge is
  /// on a set of directions 180/(k/2) deg apart (k = 2: one direction, a stretched
  /// mesh; 4: two at 90 deg; 6: three at 60 deg, the equilateral lattice; 8: four
  /// at 45 deg, a structured right-isosceles grid, whose k = 4 harmonic is only 1/3),
  /// 0 in the mean over isotropic directions. Edges count alike, unweighted by length:
  /// each is one crack facet with its two interface points, the share is the one
  /// the issue quotes, and the noise floor below is then exact.
  ///
  /// Noise floor: for N independent directions uniform in [0, 180), exp(i k theta)
  /// with k even is uniform on the unit circle, so <exp(i k theta)> has mean 0 and
  /// E|.|^2 = 1/N: |.| is Rayleigh-distributed with mean sqrt(pi / 4N) = 0.89/sqrt(N)
  /// and P(|.| > t) = exp(-N t^2). Edges of one mesh are not independent (the
  /// three edges of a near-equilateral triangle are 60 deg apart wherever it
  /// points), so a Delaunay mesh sits above 1/sqrt(N): measured 2-4 x, 0.02-0.05 on
  /// the shipped scenes' Algorithm-5 meshes, 0.09 on a 375-edge tooth
  /// (doc/model-notes.md, "Mesh edge directions").
  struct OrientationStatistics
  {
    static constexpr unsigned bins = 18;       ///< of 10 deg over [0, 180)
    static constexpr int      orders[4] = {2, 4, 6, 8};
    std::size_t              edges = 0;        ///< edges counted
    std::array<double, bins> histogram{};      ///< share of the edges per bin
    std::array<double, 4>    harmonic{};       ///< |<exp(i k theta)>| for k in orders
    double                   anisotropy = 0;   ///< the largest harmonic
    int                      order      = 0;   ///< its k
    /// Share of edges within +-10 deg of the three directions of the 6-fold pattern
    /// (lattice_direction_deg + 0, 60, 120 deg; the phase of the k = 6 harmonic):
    /// 1/3 for isotropic directions, 92 % on the Frontal-Delaunay mesh of issue 10.
    double lattice_share         = 0;
    double lattice_direction_deg = 0; ///< in [0, 60)
    /// sqrt(E|harmonic|^2) = 1/sqrt(N) for N random directions.
    double noise() const;
    /// Above the threshold and above 3 x the noise floor (so that a few hundred
    /// random directions do not warn: P(> 3/sqrt(N)) = exp(-9) per harmonic).
    bool anisotropic() const;
  };
  /// The warning threshold of the figure, 0.15: 3 x the noise floor of 400 random
  /// directions, above every Delaunay region measured (0.02-0.05 on thousands of
  /// edges, 0.09 on the 375-edge tooth) and below every Frontal-Delaunay one
  /// (0.18-0.91; the plates 0.75-0.91), doc/model-notes.md.
  constexpr double anisotropy_threshold = 0.15;

  /// The statistics of edge directions (x, y), each any length > 0.
  OrientationStatistics orientation_statistics(const std::vector<std::array<double, 2>> &directions);

  /// The statistics of the edges inside regions: edges between two triangles of one
  /// physical surface, of those listed (all if empty), and not on a physical curve.
  /// Region boundaries and curves follow the geometry, not the mesher (a straight
  /// joint is meant to be straight), and a boundary edge cannot break.
  OrientationStatistics orientation_statistics(const Mesh &mesh, const std::vector<int> &surface_tags = {});
} // namespace cfm::mesh
