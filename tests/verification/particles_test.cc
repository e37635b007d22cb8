// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// The particle generator (thesis §4.4.1) against what it promises: no two points
// closer than d_l (boundary curves aside, whose spacing is their own), saturation
// (no room left for another point), the same mesh for the same seed, triangles
// that tile the domain exactly (concave, with a hole, curved), regions and
// boundary groups as Gmsh's physical names say.
#include <cfm/mesh/particles.h>

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>

using namespace cfm;

namespace
{
  std::string write_geo(const std::string &name, const std::string &text)
  {
    const auto dir = std::filesystem::temp_directory_path() / "cfm-particles-test";
    std::filesystem::create_directories(dir);
    const auto file = (dir / (name + ".geo")).string();
    std::ofstream(file) << text;
    return file;
  }

  // An L-shaped plate (area 3) with a square hole (area 0.04), two regions split by
  // an inner line, and named boundaries.
  const char *l_shape = R"(
Point(1) = {0, 0, 0}; Point(2) = {2, 0, 0}; Point(3) = {2, 1, 0}; Point(4) = {1, 1, 0};
Point(5) = {1, 2, 0}; Point(6) = {0, 2, 0}; Point(7) = {1, 0, 0};
Point(8) = {0.4, 0.4, 0}; Point(9) = {0.6, 0.4, 0}; Point(10) = {0.6, 0.6, 0}; Point(11) = {0.4, 0.6, 0};
Line(1) = {1, 7}; Line(2) = {7, 2}; Line(3) = {2, 3}; Line(4) = {3, 4}; Line(5) = {4, 5};
Line(6) = {5, 6}; Line(7) = {6, 1}; Line(8) = {7, 4};
Line(9) = {8, 9}; Line(10) = {9, 10}; Line(11) = {10, 11}; Line(12) = {11, 8};
Curve Loop(1) = {1, 8, 5, 6, 7}; Curve Loop(2) = {9, 10, 11, 12};
Curve Loop(3) = {2, 3, 4, -8};
Plane Surface(1) = {1, 2}; Plane Surface(2) = {3};
Physical Surface("rock") = {1}; Physical Surface("steel") = {2};
Physical Curve("bottom") = {1, 2}; Physical Curve("hole") = {9, 10, 11, 12};
)";

  double area(const mesh::Mesh &m)
  {
    double a = 0;
    for (const auto &t : m.triangles)
      {
        const auto &p = m.vertices[t[0]], &q = m.vertices[t[1]], &r = m.vertices[t[2]];
        const double twice = (q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0]);
        EXPECT_GT(twice, 0) << "counter-clockwise";
        a += twice / 2;
      }
    return a;
  }
} // namespace

TEST(Particles, SpacedSaturatedAndTilingAConcaveDomainWithAHole)
{
  const double d    = 0.05;
  const auto   file = write_geo("l_shape", l_shape);
  mesh::ParticleStatistics s;
  const auto m = mesh::generate_particles(file, {d, 7, 1.0}, &s);

  // Tiles the domain: 3 - 0.04, exactly (straight boundaries).
  EXPECT_NEAR(area(m), 3 - 0.04, 1e-12);
  EXPECT_NEAR(s.area, 3 - 0.04, 1e-12);
  // The outer perimeter (the inner line between the regions excluded): 8 + 0.8.
  EXPECT_NEAR(s.perimeter, 8.8, 1e-9);

  // Spacing: interior points (after the boundary ones) at least d from every point.
  const std::size_t nb = s.n_boundary;
  double            closest = 1e300;
  for (std::size_t i = nb; i < m.vertices.size(); ++i)
    for (std::size_t j = 0; j < m.vertices.size(); ++j)
      if (i != j)
        closest = std::min(closest, std::hypot(m.vertices[i][0] - m.vertices[j][0],
                                               m.vertices[i][1] - m.vertices[j][1]));
  EXPECT_GE(closest, d * (1 - 1e-12));

  // Saturation: 20 000 random points of the domain, each within d of a vertex
  // (else another point would have fitted there).
  std::mt19937                           rng(3);
  std::uniform_real_distribution<double> u(0, 2);
  int                                    probes = 0, room = 0;
  while (probes < 20000)
    {
      const double x = u(rng), y = u(rng);
      const bool in_l = (x < 1 || y < 1), in_hole = x > 0.4 && x < 0.6 && y > 0.4 && y < 0.6;
      if (!in_l || in_hole)
        continue;
      ++probes;
      double nearest = 1e300;
      for (const auto &v : m.vertices)
        nearest = std::min(nearest, std::hypot(v[0] - x, v[1] - y));
      room += nearest >= d;
    }
  EXPECT_EQ(room, 0) << "points with room for another particle";

  // Regions from the physical surfaces: rock 2 - 0.04, steel 1.
  double rock = 0, steel = 0;
  for (std::size_t c = 0; c < m.triangles.size(); ++c)
    {
      const auto &t = m.triangles[c];
      const auto &p = m.vertices[t[0]], &q = m.vertices[t[1]], &r = m.vertices[t[2]];
      const double a = 0.5 * ((q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0]));
      (m.cell_region[c] == m.surface_tags.at("rock") ? rock : steel) += a;
    }
  EXPECT_NEAR(rock, 2 - 0.04, 1e-12);
  EXPECT_NEAR(steel, 1, 1e-12);

  // Boundary groups: 'bottom' spans x in [0, 2] at y = 0 (length 2), 'hole' 0.8.
  double bottom = 0, hole = 0;
  for (const auto &e : m.boundary_edges)
    {
      const auto  &p = m.vertices[e.vertex[0]], &q = m.vertices[e.vertex[1]];
      const double l = std::hypot(q[0] - p[0], q[1] - p[1]);
      if (e.physical_tag == m.curve_tags.at("bottom"))
        {
          bottom += l;
          EXPECT_EQ(p[1], 0.0);
          EXPECT_EQ(q[1], 0.0);
        }
      else if (e.physical_tag == m.curve_tags.at("hole"))
        hole += l;
      EXPECT_LE(l, 1.3 * d * (1 + 1e-9)); // boundary spacing in [d, 1.3 d]
    }
  EXPECT_NEAR(bottom, 2, 1e-12);
  EXPECT_NEAR(hole, 0.8, 1e-12);
}

TEST(Particles, SameSeedSameMeshAnotherSeedAnother)
{
  const auto file = write_geo("l_shape", l_shape);
  const auto a    = mesh::generate_particles(file, {0.1, 11, 1.0});
  const auto b    = mesh::generate_particles(file, {0.1, 11, 1.0});
  const auto c    = mesh::generate_particles(file, {0.1, 12, 1.0});
  EXPECT_EQ(a.vertices, b.vertices);
  EXPECT_EQ(a.triangles, b.triangles);
  EXPECT_NE(a.vertices, c.vertices);
}

TEST(Particles, DiscFollowsItsCircleAndScalesByTheLengthUnit)
{
  // A Brazilian disc of radius 40 (mm): the triangulation is the inscribed
  // polygon of the boundary points, whose area falls short of pi R^2 by the
  // chords' segments: with n chords, pi R^2 (1 - sin(2 pi/n)/(2 pi/n)) ~ (2 pi^3/3) R^2/n^2.
  const auto file = write_geo("disc", R"(
Point(1) = {0, 0, 0}; Point(2) = {40, 0, 0}; Point(3) = {0, 40, 0}; Point(4) = {-40, 0, 0};
Point(5) = {0, -40, 0};
Circle(1) = {2, 1, 3}; Circle(2) = {3, 1, 4}; Circle(3) = {4, 1, 5}; Circle(4) = {5, 1, 2};
Curve Loop(1) = {1, 2, 3, 4}; Plane Surface(1) = {1};
Physical Surface("disc") = {1}; Physical Curve("rim") = {1, 2, 3, 4};
)");
  mesh::ParticleStatistics s;
  const auto m = mesh::generate_particles(file, {3, 1, 1e-3}, &s);
  std::size_t chords = 0;
  for (const auto &e : m.boundary_edges)
    chords += e.physical_tag == m.curve_tags.at("rim");
  const double R = 0.040, n = double(chords), t = 2 * M_PI / n;
  EXPECT_NEAR(area(m), M_PI * R * R * std::sin(t) / t, 1e-12);
  for (const auto &v : m.vertices)
    EXPECT_LE(std::hypot(v[0], v[1]), R * (1 + 1e-9));
  EXPECT_NEAR(s.perimeter, 2 * M_PI * 40, 1e-3); // in the .geo's units
}

TEST(Particles, BadInputsNameTheFile)
{
  const auto unnamed = write_geo("unnamed", "Point(1) = {0,0,0}; Point(2) = {1,0,0}; Point(3) = {0,1,0};\n"
                                            "Line(1) = {1,2}; Line(2) = {2,3}; Line(3) = {3,1};\n"
                                            "Curve Loop(1) = {1,2,3}; Plane Surface(1) = {1};\n");
  // The generator's message for a file, or "" if it made a mesh.
  const auto error_of = [](const std::string &file) -> std::string {
    try
      {
        mesh::generate_particles(file, {0.1, 1, 1.0});
      }
    catch (const mesh::MeshError &e)
      {
        return e.what();
      }
    return "";
  };
  const auto e = error_of(unnamed);
  EXPECT_NE(e.find("unnamed.geo"), std::string::npos) << e;
  EXPECT_NE(e.find("no physical group"), std::string::npos) << e;
  EXPECT_THROW(mesh::generate_particles(unnamed, {0.0, 1, 1.0}), mesh::MeshError);
  // A crack embedded in a surface is not followed: refused, naming it.
  const auto embedded = write_geo("embedded", "Point(1) = {0,0,0}; Point(2) = {1,0,0}; Point(3) = {1,1,0};\n"
                                              "Point(4) = {0,1,0}; Point(5) = {0.3,0.5,0}; Point(6) = {0.7,0.5,0};\n"
                                              "Line(1) = {1,2}; Line(2) = {2,3}; Line(3) = {3,4}; Line(4) = {4,1};\n"
                                              "Line(5) = {5,6}; Curve Loop(1) = {1,2,3,4}; Plane Surface(1) = {1};\n"
                                              "Curve{5} In Surface{1}; Physical Surface(\"rock\") = {1};\n"
                                              "Physical Curve(\"crack\") = {5};\n");
  const auto crack = error_of(embedded);
  EXPECT_NE(crack.find("physical curve 'crack'"), std::string::npos) << crack;
  EXPECT_THROW(mesh::generate_particles("/nonexistent.geo", {0.1, 1, 1.0}), mesh::MeshError);
}
