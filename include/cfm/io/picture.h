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
  /// Draws the mesh edges in grey, damaged interfaces in orange and broken ones in
  /// black over the reference geometry, `width` pixels wide, as a PNG file.
  /// An 8-bit RGB image (rows top to bottom, 3 bytes a pixel) as a PNG file; a
  /// failure to write is silent (a picture never fails a run).
  void write_png(const std::string &file, unsigned width, unsigned height,
                 const std::vector<std::uint8_t> &rgb);

  void write_crack_picture(const std::string &file, const model::Model &model,
                           const dynamics::ExplicitSolver &solver, unsigned width = 1200);
} // namespace cfm::io
