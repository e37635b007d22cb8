// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// A picture of the interface state, for a person to glance at: crack.png.
#pragma once

#include <cfm/dynamics/explicit_solver.h>
#include <cfm/model/model.h>

#include <string>

namespace cfm::io
{
  /// Draws the mesh edges in grey, damaged interfaces in orange and broken ones in
  /// black over the reference geometry, `width` pixels wide, as a PNG file.
  void write_crack_picture(const std::string &file, const model::Model &model,
                           const dynamics::ExplicitSolver &solver, unsigned width = 1200);
} // namespace cfm::io
