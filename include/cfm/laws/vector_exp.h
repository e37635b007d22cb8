// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// exp(x) without branches or library calls, so that a loop calling it vectorises
// (glibc's exp is a scalar call unless -ffast-math, which cfm does not use: the
// energy balance needs IEEE semantics).
#pragma once

#include <cstdint>

namespace cfm::laws
{
  /// exp(x) to about 2 ulp for |x| <= 708 (clamped outside; no inf, no NaN for
  /// finite x). Cody-Waite reduction x = n ln2 + r, |r| <= ln2/2, then the Taylor
  /// polynomial of degree 12 in r (truncation 0.3466^13/13! = 1.6e-16 relative),
  /// then scaling by 2^n through the exponent bits.
  inline double exp_vectorizable(double x)
  {
    x = x < -708.0 ? -708.0 : (x > 708.0 ? 708.0 : x);
    // n = round(x / ln2) by the 1.5 * 2^52 shifter: its low mantissa bits then hold
    // n as an integer (floor() would do, but GCC does not vectorise it here).
    constexpr double shifter = 6755399441055744.0;
    const double     shifted = x * 1.4426950408889634074 + shifter;
    const double     n       = shifted - shifter;
    const std::int64_t n_int =
      __builtin_bit_cast(std::int64_t, shifted) - __builtin_bit_cast(std::int64_t, shifter);
    const double r = (x - n * 6.93147180369123816490e-01) - n * 1.90821492927058770002e-10;
    double p = 1.0 / 479001600.0; // 1/12!
    p = p * r + 1.0 / 39916800.0;
    p = p * r + 1.0 / 3628800.0;
    p = p * r + 1.0 / 362880.0;
    p = p * r + 1.0 / 40320.0;
    p = p * r + 1.0 / 5040.0;
    p = p * r + 1.0 / 720.0;
    p = p * r + 1.0 / 120.0;
    p = p * r + 1.0 / 24.0;
    p = p * r + 1.0 / 6.0;
    p = p * r + 0.5;
    p = p * r + 1.0;
    p = p * r + 1.0;
    // A bit cast, not memcpy: GCC vectorises the former, not the latter.
    const double scale =
      __builtin_bit_cast(double, (n_int + 1023) << 52);
    return p * scale;
  }
} // namespace cfm::laws
