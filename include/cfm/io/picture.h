// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// A picture of the interface state, for a person to glance at: crack.png.
#pragma once

#include <cfm/dynamics/explicit_solver.h>
#include <cfm/model/model.h>

#include <cstdint>
#include <string>
#include <vector>

namespace cfm::io
{
  /// An 8-bit RGB image (rows top to bottom, 3 bytes a pixel) as a PNG file; a
  /// failure to write is silent (a picture never fails a run).
  void write_png(const std::string &file, unsigned width, unsigned height,
                 const std::vector<std::uint8_t> &rgb);

  /// What crack.png shows, put together on rank 0 from every rank's share (its
  /// owned cells and points on a part; a replicated model's rank 0, whose state
  /// is whole after gather_state, draws all): segments (x0, y0, x1, y1, kind),
  /// kind 0 a mesh edge (up to 20,000 cells), 1 a damaged interface edge, 2 a
  /// broken one, and the reference geometry's bounds. Collective.
  struct CrackPicture
  {
    std::vector<double> segments;
    double              lo[2] = {0, 0}, hi[2] = {0, 0};
  };
  CrackPicture gather_crack_picture(const model::Model &model, const dynamics::ExplicitSolver &solver);

  /// Draws the mesh edges in grey, damaged interfaces in orange and broken ones
  /// in black over the reference geometry, `width` pixels wide (rank 0).
  void write_crack_picture(const std::string &file, const CrackPicture &picture, unsigned width = 1200);
} // namespace cfm::io
