// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// Regular packings of equilateral triangles (the thesis's R1 assemblage).
#pragma once

#include <cfm/mesh/mesh.h>

namespace cfm::mesh
{
  /// Rows of equilateral triangles of side d filling [x0, x0 + nx d] x [y0, y0 + ny h]
  /// with h = d sqrt(3)/2; rows alternate offset by d/2, with half-width triangles
  /// at the ends so that the sides are straight. Surface "body"; curves "bottom",
  /// "right", "top", "left". Horizontal row lines are lines of edges.
  Mesh equilateral_packing(double x0, double y0, unsigned nx, unsigned ny, double d);

  /// Adds a physical curve `name` made of the horizontal mesh edges on y = y_line
  /// with both ends in [x_begin, x_end].
  void mark_horizontal_edges(Mesh &mesh, const std::string &name, double y_line, double x_begin,
                             double x_end);
} // namespace cfm::mesh
