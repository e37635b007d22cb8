// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// Line plots as PNG (a laboratory test's stress-strain or force-displacement
// curve), drawn without a plotting library: axes, ticks with numbers, axis titles
// and a legend in a 5 x 7 bitmap font.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace cfm::io
{
  struct Curve
  {
    std::vector<double>          x, y;
    std::string                  label;
    std::array<std::uint8_t, 3>  colour{31, 119, 180};
    bool                         line    = true;  ///< join the points
    bool                         markers = false; ///< a square at each point
  };

  /// Writes `curves` into a width x height PNG with the title and axis titles;
  /// the axes span the data (y from 0 if all data are positive).
  void write_plot(const std::string &file, const std::string &title, const std::string &x_title,
                  const std::string &y_title, const std::vector<Curve> &curves,
                  unsigned width = 960, unsigned height = 640);
} // namespace cfm::io
