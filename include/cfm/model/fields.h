// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// Derived fields of a displacement vector: cell strain and stress, interface jumps.
#pragma once

#include <cfm/model/model.h>

#include <vector>

namespace cfm::model
{
  /// Per cell: strain (xx, yy, gamma_xy) and stress (xx, yy, xy) of the CST.
  void cell_strain_stress(const Model &model, const std::vector<double> &u,
                          std::vector<double> &strain, std::vector<double> &stress);

  /// Per interface point: jump in the local frame (delta_n, delta_s).
  void interface_jumps(const Model &model, const std::vector<double> &u,
                       std::vector<double> &jump);
} // namespace cfm::model

namespace cfm::model
{
  /// The bodies the model falls into when the points flagged in `broken` (one per
  /// interface point, nonzero: broken) no longer hold: cells joined by their
  /// shared nodes (elastic regions) or by an edge with an intact point (an edge
  /// holds while one of its two points does). Per cell its body, 0..count-1.
  struct Bodies
  {
    std::size_t           count = 0;
    std::vector<unsigned> of_cell;
  };
  Bodies bodies(const Model &model, const std::vector<unsigned char> &broken);
  /// The union-find under it: per node the lowest node of its piece, the cells
  /// and the first `points` interface points (those not `broken`) joining them.
  std::vector<unsigned> node_pieces(const Model &model, const std::vector<unsigned char> &broken,
                                    std::size_t points);
} // namespace cfm::model
