// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// The calibration mathematics (spec §7) against the thesis's own tables: the CCD
// matrices (Table 6-5, 7-4), the coded units (Table 6-4, 6-12, 7-3), the response
// surfaces fitted to its runs (Table 6-6 -> Eq 6-18/6-19, Table 6-13 -> Eq 6-20/6-21,
// Table 7-5 -> Eq 7-1..7-3), the Mohr-Coulomb C and phi of each run, the Newton roots
// of §6.2.4/§6.3.3, and the error messages of every way the calibration can fail.
#include <cfm/calibration/design.h>

#include <gtest/gtest.h>

#include <cmath>

using namespace cfm::calibration;

namespace
{
  // Half a unit in the last printed digit: the thesis prints coded levels to 3
  // decimals (1.414, 1.682) and micro-parameters to 2.
  constexpr double printed_3_decimals = 5e-4;
  constexpr double printed_2_decimals = 5e-3;

  bool contains(const std::string &text, const std::string &part)
  {
    return text.find(part) != std::string::npos;
  }

  template <typename F>
  std::string message_of(F &&f)
  {
    try
      {
        f();
      }
    catch (const std::invalid_argument &e)
      {
        return e.what();
      }
    return "(no exception)";
  }

  // One CCD run: micro-parameters, responses C [MPa] and phi [deg], and the CFM
  // compressive strengths sigma_1 [MPa] at the three confinements.
  struct TwoFactorRun
  {
    double c_c, phi_c, C, phi, sigma1[3];
  };

  // Table 6-6 (Augig granite), confinements 0, 4, 8 MPa (§6.2.4 b.1). Rows checked
  // against each other: corners, stars and centres carry Table 6-5's pattern of
  // c_c and phi_c values.
  const TwoFactorRun table_6_6[13] = {
    {30.53, 45.05, 7.2, 57.6, {55.98, 84.10, 151.04}},
    {91.58, 45.05, 35.7, 38.9, {147.32, 171.56, 182.38}},
    {30.53, 60.95, 15.1, 73.7, {181.74, 460.30, 570.00}},
    {91.58, 60.95, 13.7, 74.1, {180.57, 433.50, 590.34}},
    {17.88, 53.00, 3.9, 69.8, {35.87, 183.62, 287.03}},
    {104.22, 53.00, 26.4, 56.4, {181.09, 205.94, 268.65}},
    {61.05, 41.76, 35.3, 21.9, {104.08, 114.09, 121.63}},
    {61.05, 64.24, 17.3, 74.8, {245.97, 510.31, 694.55}},
    {61.05, 53.00, 11.4, 67.0, {115.40, 200.89, 308.71}},
    {61.05, 53.00, 12.1, 64.6, {107.89, 183.33, 264.81}},
    {61.05, 53.00, 10.1, 69.5, {114.47, 227.16, 358.74}},
    {61.05, 53.00, 10.2, 70.2, {106.14, 269.88, 369.24}},
    {61.05, 53.00, 11.8, 63.6, {103.95, 165.91, 248.86}}};
  const std::vector<double> granite_confinements = {0, 4, 8};

  // Table 6-13 (Transjurane sandstone), confinements 0, 3, 6 MPa (§6.3.3 b).
  const TwoFactorRun table_6_13[13] = {
    {10.00, 34.85, 4.1, 33.5, {17.19, 21.46, 37.97}},
    {30.00, 34.85, 18.2, 16.4, {48.23, 55.12, 58.96}},
    {10.00, 47.15, 2.6, 60.2, {19.02, 62.57, 103.91}},
    {30.00, 47.15, 7.9, 53.0, {53.39, 61.10, 107.10}},
    {5.86, 41.00, 1.7, 51.4, {10.65, 33.22, 59.71}},
    {34.14, 41.00, 19.2, 22.3, {56.59, 65.35, 69.94}},
    {20.00, 32.30, 13.6, 11.0, {33.01, 37.71, 41.84}},
    {20.00, 49.70, 4.6, 61.8, {36.07, 85.14, 130.87}},
    {20.00, 41.00, 8.0, 37.6, {34.45, 40.61, 59.25}},
    {20.00, 41.00, 5.7, 48.9, {35.81, 40.23, 78.54}},
    {20.00, 41.00, 6.1, 45.9, {34.03, 40.35, 70.58}},
    {20.00, 41.00, 6.0, 48.7, {36.41, 43.14, 78.68}},
    {20.00, 41.00, 5.6, 48.7, {34.91, 40.57, 77.11}}};
  const std::vector<double> sandstone_confinements = {0, 3, 6};

  // Table 7-5 (plaster): responses sigma_t, C [MPa], phi [deg] of the 20 runs of
  // Table 7-4 (the micro-parameter columns follow Table 7-3's mapping row by row).
  struct PlasterRun
  {
    double sigma_t, C, phi;
  };
  const PlasterRun table_7_5[20] = {
    {0.38, 0.69, 49.58}, {0.47, 1.91, 21.78}, {0.38, 0.60, 69.79}, {1.04, 1.86, 62.67},
    {0.31, 0.60, 62.89}, {0.81, 2.09, 39.91}, {0.31, 1.59, 70.77}, {1.11, 1.81, 70.57},
    {0.07, 1.15, 61.35}, {1.14, 2.55, 50.97}, {0.10, 0.49, 33.06}, {0.70, 0.87, 73.53},
    {0.70, 1.10, 56.53}, {0.76, 1.68, 66.39}, {0.70, 1.71, 57.46}, {0.63, 1.77, 60.41},
    {0.80, 1.93, 56.67}, {0.90, 2.14, 53.39}, {0.71, 1.53, 60.82}, {0.79, 1.71, 57.67}};

  // The printed surfaces, coefficients in the thesis's order (b0, b_i, b_ij, b_ii).
  const std::vector<double> eq_6_18 = {11.12, 7.36, -4.94, -7.48, 1.32, 6.89};
  const std::vector<double> eq_6_19 = {66.98, -4.66, 15.76, 4.78, -0.60, -7.98};
  const std::vector<double> eq_6_20 = {8.00, 5.52, -3.07, -2.20, 0.83, 0.16};
  const std::vector<double> eq_6_21 = {37.60, -8.18, 16.89, 2.48, 0.66, 0.44};
  // Eq 7-1 prints "+ 0.07x1x3 - 0.03x1x3": the second term is x2x3 (the OLS fit of
  // Table 7-5 gives b13 = 0.069 and b23 = -0.034; Eq 7-2 and 7-3 list x1x2, x1x3, x2x3).
  const std::vector<double> eq_7_1 = {0.75, 0.28, 0.14, 0.03, 0.11, 0.07, -0.03, -0.05, -0.12, -0.002};
  const std::vector<double> eq_7_2 = {1.80, 0.48, 0.09, 0.15, -0.15, -0.10, 0.11, 0.04, -0.37, -0.12};
  const std::vector<double> eq_7_3 = {57.77, -5.53, 12.28, 4.17, 5.43, 1.47, -2.82, -0.75, -1.77, 1.12};

  template <std::size_t N, typename Run>
  std::vector<double> column(const Run (&runs)[N], double Run::*member, std::size_t first_n = N)
  {
    std::vector<double> v;
    for (std::size_t r = 0; r < first_n; ++r)
      v.push_back(runs[r].*member);
    return v;
  }

  void expect_coefficients(const QuadraticSurface &fit, const std::vector<double> &printed,
                           const double tolerance, const std::string &what)
  {
    const auto names = term_names(fit.factors());
    ASSERT_EQ(fit.coefficients().size(), printed.size());
    for (std::size_t c = 0; c < printed.size(); ++c)
      EXPECT_NEAR(fit.coefficients()[c], printed[c], tolerance) << what << ", term " << names[c];
  }
} // namespace

// ---------------------------------------------------------------------------
// Design

TEST(Calibration, StarDistance)
{
  // §6.2.4 b.1: alpha = 2^(1/2) ~ 1.414; §7.2.2 b: alpha = 2^(3/4) ~ 1.682.
  EXPECT_DOUBLE_EQ(star_distance(2), std::sqrt(2.0));
  EXPECT_NEAR(star_distance(2), 1.414, printed_3_decimals);
  EXPECT_NEAR(star_distance(3), 1.682, printed_3_decimals);
}

TEST(Calibration, DesignMatrixTwoFactorsIsTable6_5)
{
  // Table 6-5, row by row (its row 12 is garbled in the text extraction; as a
  // centre (iv) between centres (iii) and (v) it is 0, 0).
  struct Row
  {
    PointKind kind;
    double    x1, x2;
  };
  const PointKind c = PointKind::corner, s = PointKind::star, o = PointKind::centre;
  const Row       table[13] = {{c, -1, -1},    {c, +1, -1},    {c, -1, +1},    {c, +1, +1},
                               {s, -1.414, 0}, {s, +1.414, 0}, {s, 0, -1.414}, {s, 0, +1.414},
                               {o, 0, 0},      {o, 0, 0},      {o, 0, 0},      {o, 0, 0},
                               {o, 0, 0}};
  const auto design = central_composite_design(2, 5);
  ASSERT_EQ(design.size(), 13u);
  for (std::size_t r = 0; r < 13; ++r)
    {
      EXPECT_EQ(design[r].kind, table[r].kind) << "run " << r + 1;
      ASSERT_EQ(design[r].coded.size(), 2u);
      EXPECT_NEAR(design[r].coded[0], table[r].x1, printed_3_decimals) << "run " << r + 1;
      EXPECT_NEAR(design[r].coded[1], table[r].x2, printed_3_decimals) << "run " << r + 1;
    }
  EXPECT_STREQ(to_string(design[0].kind), "corner");
  EXPECT_STREQ(to_string(design[4].kind), "star");
  EXPECT_STREQ(to_string(design[8].kind), "centre");
}

TEST(Calibration, DesignMatrixThreeFactorsIsTable7_4)
{
  struct Row
  {
    PointKind kind;
    double    x[3];
  };
  const PointKind c = PointKind::corner, s = PointKind::star, o = PointKind::centre;
  const double    a = 1.682;
  // Table 7-4, row by row.
  const Row table[20] = {{c, {-1, -1, -1}}, {c, {1, -1, -1}}, {c, {-1, 1, -1}}, {c, {1, 1, -1}},
                         {c, {-1, -1, 1}},  {c, {1, -1, 1}},  {c, {-1, 1, 1}},  {c, {1, 1, 1}},
                         {s, {-a, 0, 0}},   {s, {a, 0, 0}},   {s, {0, -a, 0}},  {s, {0, a, 0}},
                         {s, {0, 0, -a}},   {s, {0, 0, a}},   {o, {0, 0, 0}},   {o, {0, 0, 0}},
                         {o, {0, 0, 0}},    {o, {0, 0, 0}},   {o, {0, 0, 0}},   {o, {0, 0, 0}}};
  const auto design = central_composite_design(3, 6);
  ASSERT_EQ(design.size(), 20u);
  for (std::size_t r = 0; r < 20; ++r)
    {
      EXPECT_EQ(design[r].kind, table[r].kind) << "run " << r + 1;
      ASSERT_EQ(design[r].coded.size(), 3u);
      for (std::size_t i = 0; i < 3; ++i)
        EXPECT_NEAR(design[r].coded[i], table[r].x[i], printed_3_decimals)
          << "run " << r + 1 << ", x" << i + 1;
    }
}

TEST(Calibration, DesignOnlyForTwoOrThreeFactors)
{
  const std::string m = message_of([] { central_composite_design(4, 1); });
  EXPECT_TRUE(contains(m, "4 factors")) << m;
}

TEST(Calibration, CodedUnitsAreTable6_4_6_12_7_3)
{
  // Each row: the bounds of Table 6-3/6-11/7-2 (coded -1, +1), then the physical
  // values printed at -alpha, -1, 0, +1, +alpha (2 decimals).
  struct Row
  {
    const char *what;
    unsigned    k;
    double      lower, upper, printed[5];
  };
  const Row rows[] = {
    // Table 6-4, Augig granite: UCS = 122 MPa (Table 6-8), phi = 53 deg.
    {"Table 6-4 c_c", 2, 0.25 * 122.0, 0.75 * 122.0, {17.87, 30.50, 61.00, 91.50, 104.13}},
    {"Table 6-4 phi_c", 2, 0.85 * 53.0, 1.15 * 53.0, {41.76, 45.05, 53.00, 60.95, 64.24}},
    // Table 6-12, Transjurane sandstone: UCS = 40 MPa, phi = 41 deg (Table 6-11).
    {"Table 6-12 c_c", 2, 10.0, 30.0, {5.86, 10.00, 20.00, 30.00, 34.14}},
    {"Table 6-12 phi_c", 2, 34.85, 47.15, {32.30, 34.85, 41.00, 47.15, 49.70}},
    // Table 7-3, plaster: BTS 1.6, UCS 7.5 MPa, phi 40 deg (Table 7-1, 7-2). The
    // c_c row prints the step 1.875 as 1.88 but uses 1.875 (0.60 = 3.75 - 1.682 x 1.875).
    {"Table 7-3 t_c", 3, 1.5 * 1.6, 4.5 * 1.6, {0.76, 2.40, 4.80, 7.20, 8.84}},
    {"Table 7-3 c_c", 3, 0.25 * 7.5, 0.75 * 7.5, {0.60, 1.88, 3.75, 5.63, 6.90}},
    {"Table 7-3 phi_c", 3, 0.85 * 40.0, 1.15 * 40.0, {29.91, 34.00, 40.00, 46.00, 50.09}}};
  for (const auto &row : rows)
    {
      const auto   factor = CodedFactor::from_bounds(row.lower, row.upper);
      const double alpha  = star_distance(row.k);
      const double levels[5] = {-alpha, -1, 0, 1, alpha};
      for (std::size_t l = 0; l < 5; ++l)
        {
          // Half a unit of the printed 2nd decimal, plus rounding of products.
          EXPECT_NEAR(factor.physical(levels[l]), row.printed[l], printed_2_decimals + 1e-9)
            << row.what << ", level " << levels[l];
          EXPECT_NEAR(factor.coded(factor.physical(levels[l])), levels[l], 1e-12) << row.what;
        }
    }
  // The transformation formula of Table 6-4: c_c = 30.50 x + 61.00.
  const auto c_c = CodedFactor::from_bounds(30.50, 91.50);
  EXPECT_DOUBLE_EQ(c_c.centre, 61.00);
  EXPECT_DOUBLE_EQ(c_c.step, 30.50);
  EXPECT_TRUE(contains(message_of([] { CodedFactor::from_bounds(5, 5); }), "below the upper bound"));
}

// ---------------------------------------------------------------------------
// Response surfaces

TEST(Calibration, GraniteFitOfTable6_6IsEq6_18And6_19)
{
  // The 13 runs of Table 6-6 at the coded points of Table 6-5.
  const auto design = central_composite_design(2, 5);
  const auto C      = fit_quadratic(design, column(table_6_6, &TwoFactorRun::C), "C");
  const auto phi    = fit_quadratic(design, column(table_6_6, &TwoFactorRun::phi), "phi");
  // ±0.02: the coefficients are printed to 2 decimals and the responses to 1
  // (the OLS fit agrees with Eq 6-18/6-19 to 0.006).
  expect_coefficients(C, eq_6_18, 0.02, "Eq 6-18 (C)");
  expect_coefficients(phi, eq_6_19, 0.02, "Eq 6-19 (phi)");
  EXPECT_EQ(C.statistics().points, 13u);
  EXPECT_GT(C.r_squared(), 0.9);
  EXPECT_GT(phi.r_squared(), 0.9);
  EXPECT_GT(C.residual_standard_deviation(), 0.0);
  // The named accessors read the thesis's order: b12 is the x1*x2 term of Eq 6-18.
  EXPECT_NEAR(C.interaction(0, 1), -7.48, 0.02);
  EXPECT_NEAR(C.interaction(1, 0), -7.48, 0.02);
  EXPECT_NEAR(C.square(1), 6.89, 0.02);
  EXPECT_NEAR(C.linear(0), 7.36, 0.02);
}

TEST(Calibration, SandstoneEq6_20And6_21AreTheFitOfRunsOneToNine)
{
  // Eq 6-20/6-21 are reproduced (to 0.005) by the OLS fit of runs 1-9 of Table
  // 6-13, i.e. with only the first of the five centre runs: their intercepts 8.00
  // and 37.60 are run 9's C and phi. ±0.02 as for Eq 6-18.
  auto design = central_composite_design(2, 1);
  const auto C   = fit_quadratic(design, column(table_6_13, &TwoFactorRun::C, 9), "C");
  const auto phi = fit_quadratic(design, column(table_6_13, &TwoFactorRun::phi, 9), "phi");
  expect_coefficients(C, eq_6_20, 0.02, "Eq 6-20 (C), runs 1-9");
  expect_coefficients(phi, eq_6_21, 0.02, "Eq 6-21 (phi), runs 1-9");
}

TEST(Calibration, SandstoneFitOfAllOfTable6_13DiffersFromEq6_20InTheEvenTerms)
{
  // With all 13 runs the linear and interaction terms stay those of Eq 6-20/6-21
  // (the centre runs do not enter them), but b0, b11, b22 move: b0 becomes the mean
  // of the five centre runs (6.28 MPa, 45.96 deg). Recorded here, not hidden behind
  // a loose tolerance: the thesis's printed surfaces ignore runs 10-13.
  const auto design = central_composite_design(2, 5);
  const auto C      = fit_quadratic(design, column(table_6_13, &TwoFactorRun::C), "C");
  const auto phi    = fit_quadratic(design, column(table_6_13, &TwoFactorRun::phi), "phi");
  for (const unsigned c : {1u, 2u, 3u})
    {
      EXPECT_NEAR(C.coefficients()[c], eq_6_20[c], 0.02) << "Eq 6-20, term " << c;
      EXPECT_NEAR(phi.coefficients()[c], eq_6_21[c], 0.02) << "Eq 6-21, term " << c;
    }
  // The full-table OLS values (3 decimals of the computed fit).
  EXPECT_NEAR(C.intercept(), 6.280, 1e-3);
  EXPECT_NEAR(C.square(0), 1.691, 1e-3);
  EXPECT_NEAR(C.square(1), 1.016, 1e-3);
  EXPECT_NEAR(phi.intercept(), 45.960, 1e-3);
  EXPECT_NEAR(phi.square(0), -3.517, 1e-3);
  EXPECT_NEAR(phi.square(1), -3.742, 1e-3);
}

TEST(Calibration, PlasterFitOfTable7_5IsEq7_1To7_3)
{
  // The 20 runs of Table 7-5 at the coded points of Table 7-4; ±0.02 as for
  // Eq 6-18 (the OLS fit agrees with Eq 7-1..7-3 to 0.005, Eq 7-1's x2x3 read as
  // explained at eq_7_1).
  const auto design = central_composite_design(3, 6);
  const auto st     = fit_quadratic(design, column(table_7_5, &PlasterRun::sigma_t), "sigma_t");
  const auto C      = fit_quadratic(design, column(table_7_5, &PlasterRun::C), "C");
  const auto phi    = fit_quadratic(design, column(table_7_5, &PlasterRun::phi), "phi");
  expect_coefficients(st, eq_7_1, 0.02, "Eq 7-1 (sigma_t)");
  expect_coefficients(C, eq_7_2, 0.02, "Eq 7-2 (C)");
  expect_coefficients(phi, eq_7_3, 0.02, "Eq 7-3 (phi)");
  EXPECT_NEAR(st.interaction(1, 2), -0.03, 0.02); // the term Eq 7-1 prints as "x1x3"
}

TEST(Calibration, SurfaceValueAndGradient)
{
  // Eq 6-18 at (0.5, -0.25) by hand, and its gradient against central differences.
  const QuadraticSurface C(2, eq_6_18, "C");
  const double           x1 = 0.5, x2 = -0.25;
  EXPECT_NEAR(C.value({x1, x2}),
              11.12 + 7.36 * x1 - 4.94 * x2 - 7.48 * x1 * x2 + 1.32 * x1 * x1 + 6.89 * x2 * x2, 1e-12);
  const QuadraticSurface phi(3, eq_7_3);
  const std::vector<double> x = {0.3, -0.7, 1.1};
  const auto                g = phi.gradient(x);
  for (std::size_t i = 0; i < 3; ++i)
    {
      auto xp = x, xm = x;
      xp[i] += 1e-5;
      xm[i] -= 1e-5;
      // Central differences are exact for a quadratic up to rounding.
      EXPECT_NEAR(g[i], (phi.value(xp) - phi.value(xm)) / 2e-5, 1e-6) << "d/dx" << i + 1;
    }
  EXPECT_TRUE(contains(message_of([] { QuadraticSurface(2, {1, 2, 3}); }), "take 6 coefficients"));
}

TEST(Calibration, FitNeedsEnoughPoints)
{
  const std::vector<std::vector<double>> points = {{-1, -1}, {1, -1}, {-1, 1}, {1, 1}, {0, 0}};
  const std::string m = message_of([&] { fit_quadratic(points, {1, 2, 3, 4, 5}, "C"); });
  EXPECT_TRUE(contains(m, "5 points")) << m;
  EXPECT_TRUE(contains(m, "6 coefficients")) << m;
  EXPECT_TRUE(contains(m, "'C'")) << m;
  EXPECT_TRUE(contains(message_of([&] { fit_quadratic(points, {1, 2}); }), "2 responses"));
}

TEST(Calibration, FitRejectsRankDeficientDesign)
{
  // Corners and centres alone (9 points >= 6 coefficients) have x1^2 = x2^2 at
  // every point: the pure quadratic terms cannot be told apart without star points.
  auto design = central_composite_design(2, 5);
  design.erase(design.begin() + 4, design.begin() + 8);
  const std::string m = message_of([&] { fit_quadratic(design, std::vector<double>(9, 1.0)); });
  EXPECT_TRUE(contains(m, "rank-deficient")) << m;
  EXPECT_TRUE(contains(m, "x1^2")) << m;
  EXPECT_TRUE(contains(m, "x2^2")) << m;
}

// ---------------------------------------------------------------------------
// Mohr-Coulomb and Hoek-Brown envelopes

TEST(Calibration, MohrCoulombOfEachRunIsItsCAndPhi)
{
  // Each run's C and phi come from the line through its three strengths (§6.2.4:
  // "using the compressive strengths obtained at each run"). ±0.1: C and phi are
  // printed to 1 decimal (±0.05) and the strengths to 2 (the fit agrees to 0.05).
  for (std::size_t r = 0; r < 13; ++r)
    {
      const auto &run = table_6_6[r];
      const auto  fit = mohr_coulomb_fit(granite_confinements, {run.sigma1, run.sigma1 + 3});
      EXPECT_NEAR(fit.cohesion, run.C, 0.1) << "Table 6-6 run " << r + 1;
      EXPECT_NEAR(fit.friction_angle_degrees(), run.phi, 0.1) << "Table 6-6 run " << r + 1;
      // The identities of spec §7.3 tie the four numbers together.
      EXPECT_NEAR(fit.slope, mohr_coulomb_slope(fit.friction_angle), 1e-9 * fit.slope);
      EXPECT_NEAR(fit.uniaxial_strength, 2 * fit.cohesion * std::sqrt(fit.slope), 1e-9);
      EXPECT_GT(fit.r_squared, 0.0);
      EXPECT_LE(fit.r_squared, 1.0);
    }
  // Table 6-13, confinements 0, 3, 6 MPa (§6.3.3 b); same tolerance.
  for (std::size_t r = 0; r < 13; ++r)
    {
      const auto &run = table_6_13[r];
      const auto  fit = mohr_coulomb_fit(sandstone_confinements, {run.sigma1, run.sigma1 + 3});
      EXPECT_NEAR(fit.cohesion, run.C, 0.1) << "Table 6-13 run " << r + 1;
      EXPECT_NEAR(fit.friction_angle_degrees(), run.phi, 0.1) << "Table 6-13 run " << r + 1;
    }
}

TEST(Calibration, MohrCoulombOfExactLine)
{
  // C = 21 MPa, phi = 53 deg (Augig granite, Table 6-8) as an exact line.
  const double q = mohr_coulomb_slope(radians(53.0)), sigma_c = 2 * 21.0 * std::sqrt(q);
  const auto   fit = mohr_coulomb_fit({0, 4, 8, 12}, {sigma_c, sigma_c + 4 * q, sigma_c + 8 * q, sigma_c + 12 * q});
  EXPECT_NEAR(fit.cohesion, 21.0, 1e-9);
  EXPECT_NEAR(fit.friction_angle_degrees(), 53.0, 1e-9);
  EXPECT_NEAR(fit.r_squared, 1.0, 1e-12);
}

TEST(Calibration, MohrCoulombErrors)
{
  std::string m = message_of([] { mohr_coulomb_fit({4, 4, 4}, {100, 110, 120}); });
  EXPECT_TRUE(contains(m, "2 or more distinct")) << m;
  m = message_of([] { mohr_coulomb_fit({0}, {100}); });
  EXPECT_TRUE(contains(m, "2 or more distinct")) << m;
  m = message_of([] { mohr_coulomb_fit({0, 4}, {100}); });
  EXPECT_TRUE(contains(m, "2 sigma_3 values but 1 sigma_1")) << m;
  m = message_of([] { mohr_coulomb_fit({0, 4, 8}, {100, 101, 102}); });
  EXPECT_TRUE(contains(m, "slope q = 0.25")) << m;
}

TEST(Calibration, HoekBrownRecoversKnownParameters)
{
  // An exact intact-rock curve, sigma_ci = 122 MPa (Augig granite UCS, Table 6-8)
  // and m_i = 25 (a typical granite value, Hoek & Brown 1997): recovered to
  // round-off (the transformed problem is an exact line).
  const double        sigma_ci = 122.0, m_i = 25.0;
  std::vector<double> sigma3 = {0, 2, 4, 8, 16, 30}, sigma1;
  for (const double s3 : sigma3)
    sigma1.push_back(s3 + sigma_ci * std::sqrt(m_i * s3 / sigma_ci + 1.0));
  const auto fit = hoek_brown_fit(sigma3, sigma1);
  EXPECT_NEAR(fit.intact_strength, sigma_ci, 1e-9 * sigma_ci);
  EXPECT_NEAR(fit.m_i, m_i, 1e-9 * m_i);
  EXPECT_NEAR(fit.r_squared, 1.0, 1e-12);
}

TEST(Calibration, HoekBrownErrors)
{
  std::string m = message_of([] { hoek_brown_fit({5}, {120}); });
  EXPECT_TRUE(contains(m, "2 or more distinct")) << m;
  m = message_of([] { hoek_brown_fit({0, 5}, {120}); });
  EXPECT_TRUE(contains(m, "2 sigma_3 values but 1 sigma_1")) << m;
  m = message_of([] { hoek_brown_fit({0, 5}, {120, 4}); });
  EXPECT_TRUE(contains(m, "below sigma_3")) << m;
  // (sigma_1 - sigma_3)^2 = 100 at sigma_3 = 10 and 1100 at 20: the line
  // y = 100 sigma_3 - 900 has a negative intercept sigma_ci^2.
  m = message_of([] { hoek_brown_fit({10, 20}, {20, 20 + std::sqrt(1100.0)}); });
  EXPECT_TRUE(contains(m, "intercept")) << m;
  EXPECT_TRUE(contains(m, "-900")) << m;
}

// ---------------------------------------------------------------------------
// Newton for the targets

TEST(Calibration, NewtonGraniteTargets)
{
  // §6.2.4: "Solving them for C = 21 MPa and phi = 53 deg of Augig granite,
  // x1 = 0.443 and x2 = -0.533" (printed to 3 decimals; ±0.002 allows for the
  // 2-decimal coefficients of Eq 6-18/6-19).
  const std::vector<QuadraticSurface> surfaces = {QuadraticSurface(2, eq_6_18, "C"),
                                                  QuadraticSurface(2, eq_6_19, "phi")};
  const auto solution = solve_targets(surfaces, {21.0, 53.0});
  ASSERT_TRUE(solution.ok()) << solution.message;
  EXPECT_TRUE(solution.message.empty());
  EXPECT_NEAR(solution.coded[0], 0.443, 0.002);
  EXPECT_NEAR(solution.coded[1], -0.533, 0.002);
  EXPECT_NEAR(solution.residuals[0], 0.0, 1e-9);
  EXPECT_NEAR(solution.residuals[1], 0.0, 1e-9);

  // Physical units with Table 6-4's mapping (c_c = 30.50 x + 61.00, phi_c = 7.95 x
  // + 53.00): c_c = 74.52, phi_c = 48.76. The thesis prints c_c = 74.57 (Table 6-7):
  // that is Table 6-6's mapping (centre 61.05, step 30.53: 74.58 at this root,
  // 74.575 at the rounded x1 = 0.443), hence ±0.1 on c_c; phi_c ±0.01 (2 decimals).
  const std::vector<CodedFactor> table_6_4 = {CodedFactor::from_bounds(30.50, 91.50),
                                              CodedFactor::from_bounds(45.05, 60.95)};
  const auto physical = to_physical(table_6_4, solution.coded);
  EXPECT_NEAR(physical[0], 74.57, 0.1);
  EXPECT_NEAR(physical[1], 48.76, 0.01);
  const CodedFactor table_6_6_c_c{61.05, 30.53};
  EXPECT_NEAR(table_6_6_c_c.physical(solution.coded[0]), 74.57, 0.02);

  // The surfaces fitted here to Table 6-6 give the same root to 0.002.
  const auto design = central_composite_design(2, 5);
  const std::vector<QuadraticSurface> fitted = {
    fit_quadratic(design, column(table_6_6, &TwoFactorRun::C), "C"),
    fit_quadratic(design, column(table_6_6, &TwoFactorRun::phi), "phi")};
  const auto refit = solve_targets(fitted, {21.0, 53.0});
  ASSERT_TRUE(refit.ok()) << refit.message;
  EXPECT_NEAR(refit.coded[0], 0.443, 0.002);
  EXPECT_NEAR(refit.coded[1], -0.533, 0.002);
}

TEST(Calibration, NewtonSandstoneTargets)
{
  // §6.3.3: Eq 6-20/6-21 for C = 8.5 MPa, phi = 41 deg: x1 = 0.292, x2 = 0.323,
  // c_c = 22.92 MPa, phi_c = 42.99 deg (Table 6-12's mapping). The thesis maps the
  // rounded root (42.985 at the exact one), hence ±0.01 on phi_c.
  const std::vector<QuadraticSurface> surfaces = {QuadraticSurface(2, eq_6_20, "C"),
                                                  QuadraticSurface(2, eq_6_21, "phi")};
  const auto solution = solve_targets(surfaces, {8.5, 41.0});
  ASSERT_TRUE(solution.ok()) << solution.message;
  EXPECT_NEAR(solution.coded[0], 0.292, 0.002);
  EXPECT_NEAR(solution.coded[1], 0.323, 0.002);
  const auto physical = to_physical(
    {CodedFactor::from_bounds(10.0, 30.0), CodedFactor::from_bounds(34.85, 47.15)}, solution.coded);
  EXPECT_NEAR(physical[0], 22.92, 0.01);
  EXPECT_NEAR(physical[1], 42.99, 0.01);
}

TEST(Calibration, PlasterTensileTargetIsOutsideReachableRange)
{
  // §7.2.2 solves Eq 7-1..7-3 for sigma_t = 1.6 MPa, C = 1.75 MPa, phi = 40 deg
  // and prints x = (0.871, 0.675, -0.583). Eq 7-1 never reaches 1.6 over the
  // design space (its maximum there is 1.48 MPa; Table 7-5's largest sigma_t is
  // 1.14), and the printed root is not a root of the printed surfaces:
  const std::vector<QuadraticSurface> surfaces = {QuadraticSurface(3, eq_7_1, "sigma_t"),
                                                  QuadraticSurface(3, eq_7_2, "C"),
                                                  QuadraticSurface(3, eq_7_3, "phi")};
  const std::vector<double> printed_root = {0.871, 0.675, -0.583};
  EXPECT_NEAR(surfaces[0].value(printed_root), 1.02, 0.01);
  EXPECT_NEAR(surfaces[1].value(printed_root), 1.93, 0.01);
  EXPECT_NEAR(surfaces[2].value(printed_root), 61.37, 0.01);

  const auto solution = solve_targets(surfaces, {1.6, 1.75, 40.0});
  EXPECT_EQ(solution.status, SolveStatus::target_unreachable);
  EXPECT_FALSE(solution.ok());
  const auto [lo, hi] = range_over_box(surfaces[0], star_distance(3));
  EXPECT_NEAR(hi, 1.48, 0.01);
  EXPECT_LT(lo, 0.0);
  const std::string &m = solution.message;
  EXPECT_TRUE(contains(m, "target 1.6 of surface 1 ('sigma_t')")) << m;
  // The message names the target, its surface and the range (4 significant digits).
  EXPECT_TRUE(contains(m, "[-0.5155, 1.479]")) << m;
}

TEST(Calibration, RangeOverBoxIsExact)
{
  // y = x1^2 - x2^2 + 0.5 x1 over |x_i| <= 1: max 1.5 at (1, 0), min -1.0625 at
  // (-0.25, +-1); the interior saddle (-0.25, 0) is neither.
  const QuadraticSurface y(2, {0, 0.5, 0, 0, 1, -1});
  const auto [lo, hi] = range_over_box(y, 1.0);
  EXPECT_NEAR(lo, -1.0625, 1e-12);
  EXPECT_NEAR(hi, 1.5, 1e-12);
}

TEST(Calibration, NewtonReportsRootOutsideDesignSpace)
{
  // y1 = x1 + x2, y2 = x1 - x2: both targets lie inside the ranges (|y| <= 2 sqrt 2),
  // but the root (1.6, 1.0) has x1 beyond alpha = 1.414 by 0.1858.
  const std::vector<QuadraticSurface> surfaces = {QuadraticSurface(2, {0, 1, 1, 0, 0, 0}, "y1"),
                                                  QuadraticSurface(2, {0, 1, -1, 0, 0, 0}, "y2")};
  const auto solution = solve_targets(surfaces, {2.6, 0.6});
  EXPECT_EQ(solution.status, SolveStatus::outside_design_space);
  EXPECT_NEAR(solution.coded[0], 1.6, 1e-12);
  EXPECT_NEAR(solution.coded[1], 1.0, 1e-12);
  const std::string &m = solution.message;
  EXPECT_TRUE(contains(m, "x1 = 1.6 exceeds the limit 1.414 by 0.1858")) << m;
  EXPECT_FALSE(contains(m, "x2 =")) << m;
}

TEST(Calibration, NewtonReportsSingularJacobian)
{
  // y1 = x1^2, y2 = x2^2: both gradients vanish at the design centre.
  const std::vector<QuadraticSurface> surfaces = {QuadraticSurface(2, {0, 0, 0, 0, 1, 0}, "y1"),
                                                  QuadraticSurface(2, {0, 0, 0, 0, 0, 1}, "y2")};
  const auto solution = solve_targets(surfaces, {1.0, 1.0});
  EXPECT_EQ(solution.status, SolveStatus::singular_jacobian);
  EXPECT_TRUE(contains(solution.message, "singular at x = (0, 0)")) << solution.message;
  // From another start the same system solves.
  const auto started = solve_targets(surfaces, {1.0, 1.0}, {0.5, 0.5}, star_distance(2));
  ASSERT_TRUE(started.ok()) << started.message;
  EXPECT_NEAR(started.coded[0], 1.0, 1e-9);
  EXPECT_NEAR(started.coded[1], 1.0, 1e-9);
}

TEST(Calibration, NewtonReportsNoJointRoot)
{
  // y1 = x1, y2 = x1^2 + x2^2 + 0.2 x2: each target is reachable alone, but x1 = 1.2
  // forces y2 >= 1.43, above the target 0.5.
  const std::vector<QuadraticSurface> surfaces = {QuadraticSurface(2, {0, 1, 0, 0, 0, 0}, "y1"),
                                                  QuadraticSurface(2, {0, 0, 0.2, 0, 1, 1}, "y2")};
  const auto solution = solve_targets(surfaces, {1.2, 0.5});
  // Newton walks to the residual's local minimum near x2 = -0.1 (where dy2/dx2 = 0)
  // and the line search can no longer reduce |F|.
  EXPECT_EQ(solution.status, SolveStatus::not_converged) << to_string(solution.status);
  EXPECT_TRUE(contains(solution.message, "line search stalled at x = (")) << solution.message;
  EXPECT_TRUE(contains(solution.message, "not be reachable together")) << solution.message;
}

TEST(Calibration, DesignPointStartsFindTheRootTheCentreMisses)
{
  // y1 = x1^2, y2 = x2^2: singular at the centre; the roots (+-1, +-1) are all
  // sqrt 2 from it, and a corner start reaches one. The result says where it
  // started.
  const std::vector<QuadraticSurface> singular = {QuadraticSurface(2, {0, 0, 0, 0, 1, 0}, "y1"),
                                                  QuadraticSurface(2, {0, 0, 0, 0, 0, 1}, "y2")};
  const auto found = solve_targets_from_design_points(singular, {1.0, 1.0});
  ASSERT_TRUE(found.ok()) << found.message;
  EXPECT_EQ(found.start.size(), 2u);
  EXPECT_NEAR(std::abs(found.coded[0]), 1.0, 1e-9);
  EXPECT_NEAR(std::abs(found.coded[1]), 1.0, 1e-9);
  // y1 = x1, y2 = (x2 - 1)^2 - 0.25 = x2^2 - 2 x2 + 0.75 with targets (0, 0): the
  // roots are x2 = 0.5 and 1.5; Newton from the centre reaches 0.5 and stays there.
  const std::vector<QuadraticSurface> two_roots = {
    QuadraticSurface(2, {0, 1, 0, 0, 0, 0}, "y1"), QuadraticSurface(2, {0.75, 0, -2, 0, 0, 1}, "y2")};
  const auto nearest = solve_targets_from_design_points(two_roots, {0.0, 0.0});
  ASSERT_TRUE(nearest.ok()) << nearest.message;
  EXPECT_TRUE(nearest.start.empty()); // the centre's own root
  EXPECT_NEAR(nearest.coded[1], 0.5, 1e-9);
  // No joint root anywhere: the centre's message, with the starts tried.
  const std::vector<QuadraticSurface> none = {QuadraticSurface(2, {0, 1, 0, 0, 0, 0}, "y1"),
                                              QuadraticSurface(2, {0, 0, 0.2, 0, 1, 1}, "y2")};
  const auto failed = solve_targets_from_design_points(none, {1.2, 0.5});
  EXPECT_EQ(failed.status, SolveStatus::not_converged);
  EXPECT_TRUE(contains(failed.message, "line search stalled")) << failed.message;
  EXPECT_TRUE(contains(failed.message, "8 corner and axial points")) << failed.message;
}

TEST(Calibration, SolveArgumentErrors)
{
  const std::vector<QuadraticSurface> surfaces = {QuadraticSurface(2, eq_6_18, "C"),
                                                  QuadraticSurface(2, eq_6_19, "phi")};
  EXPECT_TRUE(contains(message_of([&] { solve_targets(surfaces, {21.0}); }), "2 surfaces but 1 targets"));
  EXPECT_TRUE(contains(message_of([&] { solve_targets({surfaces[0]}, {21.0}); }), "has 2 factors"));
  EXPECT_TRUE(contains(message_of([&] { solve_targets(surfaces, {21.0, 53.0}, {0}, 1.0); }),
                       "start point of dimension 1"));
  // A target beyond the granite surface's range over the design space.
  const auto solution = solve_targets(surfaces, {21.0, 90.0});
  EXPECT_EQ(solution.status, SolveStatus::target_unreachable);
  EXPECT_TRUE(contains(solution.message, "target 90 of surface 2 ('phi')")) << solution.message;
}
