// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// exp(x), log(x) and x^y without branches or library calls, so that a loop calling
// them vectorises (glibc's are scalar calls unless -ffast-math, which cfm does not
// use: the energy balance needs IEEE semantics).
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

  /// log(x) to about 2 ulp for normal x > 0; x is clamped to [1e-300, 1e300] (no
  /// inf, no NaN, no trap for any finite x, so that a lane a select discards may
  /// take any value). x = 2^k m with m in [sqrt(1/2), sqrt(2)), then log m =
  /// 2 atanh(s), s = (m - 1)/(m + 1), |s| <= 0.1716, by its series to s^23
  /// (truncation 0.1716^24/25 = 1.7e-20 relative), and k ln2 in two parts.
  inline double log_vectorizable(double x)
  {
    x = x < 1e-300 ? 1e-300 : (x > 1e300 ? 1e300 : x);
    const std::int64_t bits = __builtin_bit_cast(std::int64_t, x);
    // The mantissa with the exponent of 1, in [1, 2); halved above sqrt(2).
    double             m = __builtin_bit_cast(double, (bits & 0x000fffffffffffffLL) | 0x3ff0000000000000LL);
    const bool         high = m > 1.4142135623730950488;
    m                       = high ? 0.5 * m : m;
    // The biased exponent as a double through the 2^52 bits (an int64 -> double
    // conversion does not vectorise without AVX-512).
    const double e = __builtin_bit_cast(double, (bits >> 52) | 0x4330000000000000LL) -
                     4503599627370496.0;
    const double k  = e - 1023.0 + (high ? 1.0 : 0.0);
    const double s  = (m - 1.0) / (m + 1.0);
    const double s2 = s * s;
    double       p  = 1.0 / 23.0;
    p = p * s2 + 1.0 / 21.0;
    p = p * s2 + 1.0 / 19.0;
    p = p * s2 + 1.0 / 17.0;
    p = p * s2 + 1.0 / 15.0;
    p = p * s2 + 1.0 / 13.0;
    p = p * s2 + 1.0 / 11.0;
    p = p * s2 + 1.0 / 9.0;
    p = p * s2 + 1.0 / 7.0;
    p = p * s2 + 1.0 / 5.0;
    p = p * s2 + 1.0 / 3.0;
    // log m = 2s + 2 s^3 p(s^2): the leading term kept apart for its accuracy.
    const double log_m = 2.0 * s + 2.0 * s * s2 * p;
    return k * 6.93147180369123816490e-01 + (k * 1.90821492927058770002e-10 + log_m);
  }

  /// x^y = exp(y log x) for x > 0 (clamped as log_vectorizable): relative error
  /// about (2 + |y log x|) ulp, 6 ulp for R6's xi = 0.2 at x = 1e-9.
  inline double pow_vectorizable(const double x, const double y)
  {
    return exp_vectorizable(y * log_vectorizable(x));
  }
} // namespace cfm::laws
