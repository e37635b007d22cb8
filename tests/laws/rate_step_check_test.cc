// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// The explicit step's check of a rate law (laws/rate_step_check.h) on R6's PMMA
// interface at a node of the thesis's mesh (hypotenuse 0.1 mm): a law without a rate
// passes, RD-F with the step's own rate (Eq 8-3 literally, tau = 0) fails, and the
// response time `auto` chooses gives the law's converged response: the same peak and
// dissipation at the run's step as at a 64 times smaller one, which the check itself
// never ran.
#include <cfm/laws/law.h>
#include <cfm/laws/rate_step_check.h>

#include <gtest/gtest.h>

#include <cmath>

using namespace cfm::laws;

namespace
{
  CohesiveProperties pmma() // reference-cases.md R6
  {
    CohesiveProperties c;
    c.normal_stiffness = 5.83e14;
    c.shear_stiffness  = 2.89e14;
    c.tensile_strength = 75e6;
    c.cohesion         = 75e6;
    c.ultimate_opening = 7.54e-6;
    return c;
  }

  /// A DG node of a right isosceles triangle with legs L = 70.7 um (hypotenuse 0.1 mm)
  /// on a leg's interface: a third of the triangle's mass rho L^2/2 over the node's
  /// interface length L/2, and the bulk's stiffness ~E over the same length.
  RateCheckNode thesis_node()
  {
    const double L = 0.0707e-3, rho = 1180, E = 3.09e9;
    return {(rho * L * L / 6) / (L / 2), E / (L / 2)};
  }

  /// Half the reduced model's own stable step 2 sqrt(mu/(k + 2 k_t)) (the shipped
  /// scenes run at 0.4-0.5 of the mesh's bound).
  double run_step(const RateCheckNode &n)
  {
    return 0.5 * 2 * std::sqrt(n.mass_per_area / (n.stiffness_per_area + 2 * 5.83e14));
  }

  std::shared_ptr<const Law> rd_f(const std::string &tau)
  {
    return make_law("RD-F", pmma(), {{"Opening rate relaxation time [s]", tau}});
  }
} // namespace

TEST(RateStepCheck, ALawWithoutRatePasses)
{
  const auto node = thesis_node();
  const auto c    = check_rate_step(*make_law("RI", pmma()), node, run_step(node));
  EXPECT_TRUE(c.passed) << c.describe();
  // The control: the four drives bring the point to t_c (75 MPa), each peak sampled
  // to better than 1 % at the run's step.
  ASSERT_EQ(c.cases.size(), 4u);
  for (const auto &k : c.cases)
    EXPECT_NEAR(k.peak_fine, 75e6, 0.01 * 75e6) << k.speed;
}

TEST(RateStepCheck, TheStepsOwnRateChattersAndRaisesTheStrength)
{
  // RD-F1 with tau = 0: the traction's slope in the rate (unbounded as the rate goes to
  // 0, xi = 0.2) makes the law a dashpot the step cannot damp; the rates alternate in
  // sign, a closing step has no rate effect, and the chatter pumps t'_c up. The peak at
  // the run's step must be far above the one at a 16 times smaller step (measured:
  // 2-50 times), and the check must say so.
  const auto node = thesis_node();
  const auto c    = check_rate_step(*rd_f("0"), node, run_step(node));
  EXPECT_FALSE(c.passed) << c.describe();
  EXPECT_GT(c.worst().peak_step, 1.5 * c.worst().peak_fine) << c.describe();
}

TEST(RateStepCheck, AutoChoosesTheSmallestTimeThatConverges)
{
  const auto                 node = thesis_node();
  const double               dt   = run_step(node);
  std::vector<RateStepCheck> tried;
  const auto chosen = choose_rate_time(*rd_f("auto"), node, dt, &tried);
  ASSERT_TRUE(chosen);
  ASSERT_GE(tried.size(), 2u);
  EXPECT_TRUE(tried.back().passed);
  EXPECT_FALSE(tried[tried.size() - 2].passed); // the ladder's previous time does not
  EXPECT_EQ(tried.front().rate_time, 0.0);
  EXPECT_DOUBLE_EQ(chosen->rate_time(), tried.back().rate_time);
  // Independent of the check: the chosen law at the run's step against the same law
  // at dt/64, at the check's speeds: peak and dissipated energy within the check's
  // 5 % (the fastest drive reaches t'_c in 2 steps, so its dissipation carries the
  // step's sampling error: 3.6 % measured; the slower ones agree to < 1 %).
  const auto against_64 = check_rate_step(*chosen, node, dt, 0.05, 64);
  for (std::size_t i = 1; i < against_64.cases.size(); ++i)
    EXPECT_LT(against_64.cases[i].difference, 0.01) << against_64.cases[i].speed;
  EXPECT_TRUE(against_64.passed) << against_64.describe();
}
