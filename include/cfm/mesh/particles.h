// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// The thesis's particle generator (§4.4.1): random points at least d_l apart in any
// 2-D domain drawn in Gmsh, Delaunay-triangulated; every triangle a fragment.
#pragma once

#include <cfm/mesh/mesh.h>

#include <string>
#include <vector>

namespace cfm::mesh
{
  struct ParticleSettings
  {
    double        minimum_spacing = 0; ///< d_l, in the .geo's units
    unsigned long seed            = 1; ///< `Mesh seed`: the same seed, the same mesh
    double        length_unit     = 1; ///< the .geo's unit [m]
    /// Random darts per grid cell (side d_l/sqrt 2) in each sweep of the
    /// saturation phase; sweeps repeat until one inserts nothing.
    unsigned      darts_per_cell = 64;
  };

  struct ParticleStatistics
  {
    double      area = 0, perimeter = 0;   ///< S_D, P_D in the .geo's units
    double      n_max = 0;                 ///< Eq 4-24
    std::size_t n_insert = 0;              ///< every point, boundary included
    std::size_t n_boundary = 0;            ///< of which on the boundary curves
  };

  /// Points on the domain's curves at equal arc-length spacing in [d_l, 1.3 d_l]
  /// (shorter only on curves shorter than 2 d_l), then random sequential addition
  /// inside, each new point at least d_l from every other, until saturation (no
  /// dart in a sweep over the uncovered grid cells finds room); the Delaunay
  /// triangulation of all points (Gmsh), restricted to the surfaces. Boundary
  /// segments are shorter than sqrt(2) d_l and every interior point lies at least
  /// d_l from their ends, so each segment is a Delaunay edge (Gabriel) and the
  /// triangulation follows the boundary, concave or curved. Physical surfaces give
  /// the regions, physical curves the boundary edges, as read_gmsh would.
  /// Throws MeshError naming the file for a surface without a physical group, a
  /// spacing that does not fit the domain, or a boundary the triangulation missed.
  Mesh generate_particles(const std::string &geo_file, const ParticleSettings &settings,
                          ParticleStatistics *statistics = nullptr);

  /// Eq 4-24: n_max = 2 S_D/(sqrt(3) d_l^2) - P_D/(2 d_l) + 1.
  double maximum_points(double area, double perimeter, double minimum_spacing);
} // namespace cfm::mesh
