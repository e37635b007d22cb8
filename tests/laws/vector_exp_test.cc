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
