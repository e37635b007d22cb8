// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// The edge-orientation figure (issue 10 item 6, include/cfm/mesh/mesh.h) on
// meshes and direction sets whose harmonics follow by hand: a structured
// right-isosceles grid, an equilateral lattice, a stretched set, random directions.
#include <cfm/mesh/mesh.h>

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "../support/test_meshes.h"

using namespace cfm;

namespace
{
  /// A parallelogram patch of the equilateral lattice, n x n rhombi of side 1,
  /// each cut into two equilateral triangles, turned by `turn` [rad]: every edge
  /// points along turn + 0, 60 or 120 deg.
  mesh::Mesh equilateral(const unsigned n, const double turn)
  {
    mesh::Mesh m;
    m.source = "equilateral";
    const double c = std::cos(turn), s = std::sin(turn);
    for (unsigned j = 0; j <= n; ++j)
      for (unsigned i = 0; i <= n; ++i)
        {
          const double x = i + 0.5 * j, y = j * std::sqrt(3.0) / 2;
          m.vertices.push_back({c * x - s * y, s * x + c * y});
        }
    auto v = [&](unsigned i, unsigned j) { return j * (n + 1) + i; };
    for (unsigned j = 0; j < n; ++j)
      for (unsigned i = 0; i < n; ++i)
        {
          m.triangles.push_back({v(i, j), v(i + 1, j), v(i, j + 1)});
          m.triangles.push_back({v(i + 1, j), v(i + 1, j + 1), v(i, j + 1)});
          m.cell_region.push_back(1);
          m.cell_region.push_back(1);
        }
    m.surface_tags["body"] = 1;
    return m;
  }

  double harmonic(const mesh::OrientationStatistics &o, const int k)
  {
    return o.harmonic[k / 2 - 1]; // orders 2, 4, 6, 8
  }
} // namespace

// Squares split by one diagonal: interior edges at 0 deg (n(n-1) of them), 90 deg
// (n(n-1)) and 45 deg (n^2). exp(i 8 theta) = 1 on each, so k = 8 gives exactly 1;
// k = 4 gives (n(n-1) + n(n-1) - n^2)/N = (n-2)/(3n-2) (45 deg counts -1), which
// tends to 1/3: the k = 4 harmonic alone would miss this grid (why k = 8 is in).
// k = 2 and 6: the 0 and 90 deg edges cancel and the diagonals give +-i: n/(3n-2).
TEST(EdgeOrientation, RightIsoscelesGridIsFourFold)
{
  const unsigned n = 20;
  const auto     o = mesh::orientation_statistics(test::rectangle(n, n, 1.0, 1.0, false));
  const double   N = 3.0 * n * n - 2.0 * n;
  ASSERT_EQ(o.edges, std::size_t(N));
  EXPECT_NEAR(harmonic(o, 8), 1.0, 1e-12);
  EXPECT_NEAR(harmonic(o, 4), (n - 2.0) / (3.0 * n - 2.0), 1e-12);
  EXPECT_NEAR(harmonic(o, 2), n / (3.0 * n - 2.0), 1e-12);
  EXPECT_NEAR(harmonic(o, 6), n / (3.0 * n - 2.0), 1e-12);
  EXPECT_GT(harmonic(o, 4), mesh::anisotropy_threshold);
  EXPECT_NEAR(o.anisotropy, 1.0, 1e-12);
  EXPECT_EQ(o.order, 8);
  EXPECT_TRUE(o.anisotropic());
  // 0 deg in bin 0, 45 in bin 4 (40-50), 90 in bin 9 (90-100).
  EXPECT_NEAR(o.histogram[0], n * (n - 1.0) / N, 1e-12);
  EXPECT_NEAR(o.histogram[4], n * double(n) / N, 1e-12);
  EXPECT_NEAR(o.histogram[9], n * (n - 1.0) / N, 1e-12);
}

// Alternating diagonals (45 and 135 deg, n^2/2 each for even n): k = 2 cancels
// exactly, k = 4 is (n-2)/(3n-2) again, k = 8 still 1.
TEST(EdgeOrientation, CrossedGridIsFourFold)
{
  const unsigned n = 20;
  const auto     o = mesh::orientation_statistics(test::rectangle(n, n, 1.0, 1.0, true));
  EXPECT_NEAR(harmonic(o, 2), 0.0, 1e-12);
  EXPECT_NEAR(harmonic(o, 4), (n - 2.0) / (3.0 * n - 2.0), 1e-12);
  EXPECT_NEAR(o.anisotropy, 1.0, 1e-12);
  EXPECT_EQ(o.order, 8);
}

// The Frontal-Delaunay ideal: every edge on turn + 0/60/120 deg, so exp(i 6 theta)
// = exp(i 6 turn) on each edge: k = 6 gives 1, every edge is on the 6-fold pattern
// and its direction is the turn.
TEST(EdgeOrientation, EquilateralLatticeIsSixFold)
{
  for (const double turn_deg : {0.0, 17.0, 59.0})
    {
      const auto o = mesh::orientation_statistics(equilateral(20, turn_deg * M_PI / 180));
      EXPECT_NEAR(harmonic(o, 6), 1.0, 1e-12) << turn_deg;
      EXPECT_EQ(o.order, 6) << turn_deg;
      EXPECT_NEAR(o.lattice_share, 1.0, 1e-12) << turn_deg;
      EXPECT_NEAR(o.lattice_direction_deg, turn_deg, 1e-9) << turn_deg;
      EXPECT_TRUE(o.anisotropic());
    }
}

// A stretched mesh: directions spread evenly over 30 +- a deg give
// |<exp(i k theta)>| = sin(k a)/(k a), largest for k = 2 (0.9949 at a = 5 deg).
TEST(EdgeOrientation, NarrowSpreadIsTwoFold)
{
  const double a = 5 * M_PI / 180, centre = 30 * M_PI / 180;
  std::vector<std::array<double, 2>> d;
  const int m = 100000;
  for (int j = 0; j < m; ++j)
    {
      const double t = centre - a + 2 * a * (j + 0.5) / m; // midpoint rule, error ~ 1/m^2
      d.push_back({std::cos(t), std::sin(t)});
    }
  const auto o = mesh::orientation_statistics(d);
  for (const int k : {2, 4, 6, 8})
    EXPECT_NEAR(harmonic(o, k), std::sin(k * a) / (k * a), 1e-6) << k;
  EXPECT_EQ(o.order, 2);
  EXPECT_NEAR(o.histogram[2] + o.histogram[3], 1.0, 1e-12); // 25-35 deg
}

// N directions uniform in [0, 360): exp(i k theta), k even, is uniform on the unit
// circle, |mean| Rayleigh with E|mean|^2 = 1/N and P(|mean| > t) = exp(-N t^2).
// N = 2000: the figure exceeds 4/sqrt(N) = 0.089 with probability 4 exp(-16) =
// 5e-7 (four harmonics) and the threshold 0.15 with 4 exp(-45). The share on the
// 6-fold pattern is 20/60 = 1/3 with binomial s.d. sqrt(2/9/N) = 0.011; 0.05 is
// ~4.5 s.d. (the pattern's direction is fitted to the same edges, a bias of the
// order of the k = 6 harmonic, ~0.02).
TEST(EdgeOrientation, RandomDirectionsStayBelowTheThreshold)
{
  std::mt19937                           random(20261217);
  std::uniform_real_distribution<double> angle(0, 2 * M_PI), length(0.5, 2);
  for (int trial = 0; trial < 5; ++trial)
    {
      std::vector<std::array<double, 2>> d;
      const std::size_t N = 2000;
      for (std::size_t j = 0; j < N; ++j)
        {
          const double t = angle(random), l = length(random);
          d.push_back({l * std::cos(t), l * std::sin(t)});
        }
      const auto o = mesh::orientation_statistics(d);
      EXPECT_LT(o.anisotropy, 4 / std::sqrt(double(N))) << trial;
      EXPECT_LT(o.anisotropy, mesh::anisotropy_threshold) << trial;
      EXPECT_FALSE(o.anisotropic()) << trial;
      EXPECT_NEAR(o.lattice_share, 1.0 / 3, 0.05) << trial;
      EXPECT_NEAR(o.noise(), 1 / std::sqrt(double(N)), 1e-15);
    }
  // A few random directions may exceed 0.15 by chance (N = 50: P ~ 4 exp(-1.1)),
  // which is why a warning needs 3 x the noise floor too.
  std::vector<std::array<double, 2>> few{{1, 0}, {0.9, 0.1}, {1, 0.05}};
  const auto o = mesh::orientation_statistics(few);
  EXPECT_GT(o.anisotropy, mesh::anisotropy_threshold);
  EXPECT_FALSE(o.anisotropic()); // 3 edges: 3/sqrt(3) > 1
}

// Only edges between two triangles of one listed surface count: nx = 10 columns,
// the left 5 in surface "a": inside "a" there are 5 (ny-1) horizontal, 4 ny vertical
// (x = 0.5 is the border with "b") and 5 ny diagonal edges.
TEST(EdgeOrientation, CountsEdgesInsideTheListedSurfaces)
{
  const unsigned nx = 10, ny = 6;
  auto           m = test::rectangle(nx, ny, 1.0, 0.6, true, [](double x, double) {
    return x < 0.5 ? std::string("a") : std::string("b");
  });
  const auto a = mesh::orientation_statistics(m, {m.surface_tags.at("a")});
  EXPECT_EQ(a.edges, 5u * (ny - 1) + 4u * ny + 5u * ny);
  const auto both = mesh::orientation_statistics(m);
  EXPECT_EQ(both.edges, 2 * a.edges);
  // An edge on a physical curve (an embedded joint) does not count either.
  m.boundary_edges.push_back({{0, nx + 2}, 200}); // the diagonal of the first square
  EXPECT_EQ(mesh::orientation_statistics(m, {m.surface_tags.at("a")}).edges, a.edges - 1);
  EXPECT_EQ(mesh::orientation_statistics(m, {12345}).edges, 0u);
}

TEST(EdgeOrientation, ZeroLengthEdgeIsAnError)
{
  try
    {
      mesh::orientation_statistics(std::vector<std::array<double, 2>>{{1, 0}, {0, 0}});
      FAIL() << "no error";
    }
  catch (const mesh::MeshError &e)
    {
      EXPECT_NE(std::string(e.what()).find("zero or non-finite length"), std::string::npos);
    }
}
