// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// Numbers in messages.
#pragma once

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
    // Rounded up: take the next lower value of the last digit.
    std::snprintf(buf, sizeof buf, "%.*e", digits - 1, x); // d.ddddde±XX
    std::string       text(buf);
    const std::size_t e = text.find('e');
    std::string       mantissa = text.substr(0, e);
    mantissa.erase(mantissa.find('.'), 1);
    const long long lower    = std::atoll(mantissa.c_str()) - (x > 0 ? 1 : -1);
    const int       exponent = std::atoi(text.c_str() + e + 1) - (digits - 1);
    std::snprintf(buf, sizeof buf, "%lldE%d", lower, exponent);
    std::snprintf(buf, sizeof buf, "%.*g", digits, std::strtod(buf, nullptr));
    if (std::strtod(buf, nullptr) <= x)
      return buf;
    std::snprintf(buf, sizeof buf, "%.17g", x); // exact: always accepted
    return buf;
  }
} // namespace cfm::dynamics
