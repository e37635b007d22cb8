// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// Numbers in messages.
#pragma once

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace cfm::dynamics
{
  /// x as short decimal text (`digits` significant digits) whose value does not
  /// exceed x: a bound that a message prints ("use at most ...") is accepted when
  /// it is typed back, which a value rounded to nearest is not, half the time.
  inline std::string number_at_most(const double x, const int digits = 6)
  {
    char buf[48];
    std::snprintf(buf, sizeof buf, "%.*g", digits, x);
    if (std::strtod(buf, nullptr) <= x)
      return buf;
    // Rounded up: truncate the mantissa to `digits` digits instead.
    const double unit = std::pow(10.0, std::floor(std::log10(std::abs(x))) - (digits - 1));
    std::snprintf(buf, sizeof buf, "%.*g", digits, std::floor(x / unit) * unit);
    if (std::strtod(buf, nullptr) <= x)
      return buf;
    std::snprintf(buf, sizeof buf, "%.17g", x); // exact: always accepted
    return buf;
  }
} // namespace cfm::dynamics
