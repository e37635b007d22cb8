// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// The kernels' branch-free exp against glibc's.
#include <cfm/laws/vector_exp.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>

TEST(VectorExp, AgreesWithTheLibraryToAFewUlp)
{
  const double ulp  = std::numeric_limits<double>::epsilon();
  double       worst = 0, worst_law = 0;
  // The whole range, and densely the law's range (-1, 0]: exp(-delta/delta_c).
  for (int i = 0; i <= 2000000; ++i)
    {
      const double x   = -708 + 1416.0 * i / 2000000;
      const double ref = std::exp(x);
      worst            = std::max(worst, std::abs(cfm::laws::exp_vectorizable(x) - ref) / ref);
      const double y   = -1.0 * i / 2000000;
      const double r2  = std::exp(y);
      worst_law        = std::max(worst_law, std::abs(cfm::laws::exp_vectorizable(y) - r2) / r2);
    }
  std::printf("vector exp: worst relative error %.2f ulp on [-708, 708], %.2f ulp on [-1, 0]\n",
              worst / ulp, worst_law / ulp);
  // Cody-Waite reduction plus a degree-12 Taylor polynomial: ~1 ulp of truncation
  // and rounding; 4 ulp leaves room for FMA and no room for a wrong coefficient.
  EXPECT_LT(worst, 4 * ulp);
  EXPECT_LT(worst_law, 4 * ulp);
  EXPECT_EQ(cfm::laws::exp_vectorizable(0.0), 1.0);
  EXPECT_EQ(cfm::laws::exp_vectorizable(-1e6), cfm::laws::exp_vectorizable(-708.0)); // clamped
  EXPECT_TRUE(std::isfinite(cfm::laws::exp_vectorizable(1e6)));
}

TEST(VectorLog, AgreesWithTheLibraryToAFewUlp)
{
  const double ulp   = std::numeric_limits<double>::epsilon();
  double       worst = 0, worst_abs_near_one = 0;
  // Log-uniformly over [1e-300, 1e300], and densely around 1 (where log -> 0 and
  // a relative error is ill-posed: the absolute error in ulp of 1 is what counts).
  for (int i = 0; i <= 2000000; ++i)
    {
      const double x   = std::pow(10.0, -300 + 600.0 * i / 2000000);
      const double ref = std::log(x);
      if (std::abs(ref) > 1e-3)
        worst = std::max(worst, std::abs(cfm::laws::log_vectorizable(x) - ref) / std::abs(ref));
      const double y = 0.5 + 1.5 * i / 2000000;
      worst_abs_near_one =
        std::max(worst_abs_near_one, std::abs(cfm::laws::log_vectorizable(y) - std::log(y)));
    }
  std::printf("vector log: worst relative error %.2f ulp on [1e-300, 1e300], worst absolute "
              "error %.2f ulp of 1 on [0.5, 2]\n",
              worst / ulp, worst_abs_near_one / ulp);
  // atanh series to s^23 (truncation 2e-20) plus rounding: ~1-2 ulp; 4 ulp leaves
  // room for FMA and none for a wrong coefficient or a wrong exponent extraction.
  EXPECT_LT(worst, 4 * ulp);
  EXPECT_LT(worst_abs_near_one, 2 * ulp);
  EXPECT_EQ(cfm::laws::log_vectorizable(1.0), 0.0);
  EXPECT_TRUE(std::isfinite(cfm::laws::log_vectorizable(0.0)));  // clamped, no -inf
  EXPECT_TRUE(std::isfinite(cfm::laws::log_vectorizable(-1.0))); // clamped, no NaN
}

TEST(VectorPow, AgreesWithTheLibraryOverTheRateLawsRange)
{
  // The rate laws' bracket (rate/(r - (1-alpha) rate))^exponent: bases 1e-12..1e3,
  // exponents 0.2 (RD-F1's xi) to 2.5 (RD-P3's eta).
  const double ulp   = std::numeric_limits<double>::epsilon();
  double       worst = 0;
  for (const double y : {0.2, 1.0, 1.5, 2.5})
    for (int i = 0; i <= 200000; ++i)
      {
        const double x   = std::pow(10.0, -12 + 15.0 * i / 200000);
        const double ref = std::pow(x, y);
        worst = std::max(worst, std::abs(cfm::laws::pow_vectorizable(x, y) - ref) / ref);
      }
  std::printf("vector pow: worst relative error %.2f ulp\n", worst / ulp);
  // exp's 2 ulp plus log's error times |y log x| <= 2.5 x 27.6 = 69 at most: the
  // bound (2 + |y log x|) ulp of the header; measured well inside it.
  EXPECT_LT(worst, 72 * ulp);
  EXPECT_EQ(cfm::laws::pow_vectorizable(1.0, 0.2), 1.0);
}
