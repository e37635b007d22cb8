// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// The mesh through the Gmsh API (issue 11 item 1): one mesh written by Gmsh as
// ASCII 4.1, binary 4.1 and ASCII 2.2 reads into the same mesh (the same
// coordinates, triangles, regions and boundary edges, numbered as Gmsh lists them); a curve in two
// physical groups bounds in both; a .geo is meshed in this process, with its
// DefineConstant parameters; and the faults the reader refuses name the file.
#include <cfm/mesh/gmsh_session.h>
#include <cfm/mesh/mesh.h>

#include <gmsh.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <unistd.h>

using namespace cfm;

namespace
{
  const std::string data = CFM_SCENE_DATA;

  std::string scratch()
  {
    const auto dir = std::filesystem::temp_directory_path() /
                     ("cfm-gmsh-reader-" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    return dir.string();
  }

  /// The mesh file `from` rewritten by Gmsh in format `version` (ASCII or binary).
  std::string rewrite(const std::string &from, const std::string &to, const double version,
                      const bool binary)
  {
    mesh::GmshSession session;
    gmsh::open(from);
    gmsh::option::setNumber("Mesh.MshFileVersion", version);
    gmsh::option::setNumber("Mesh.Binary", binary ? 1 : 0);
    gmsh::write(to);
    return to;
  }

  /// The mesh as sorted lists of coordinates, so that two numberings of one mesh
  /// compare equal (Gmsh orders the nodes of a 2.2 file otherwise than a 4.1 one).
  struct Canonical
  {
    using Point = std::array<double, 2>;
    std::vector<Point>                                   vertices;
    std::vector<std::pair<std::array<Point, 3>, int>>    triangles; ///< rotated to start at the least
    std::vector<std::pair<std::array<Point, 2>, int>>    edges;     ///< sorted ends
    explicit Canonical(const mesh::Mesh &m) : vertices(m.vertices)
    {
      std::sort(vertices.begin(), vertices.end());
      for (std::size_t c = 0; c < m.triangles.size(); ++c)
        {
          std::array<Point, 3> t;
          for (int k = 0; k < 3; ++k)
            t[k] = m.vertices[m.triangles[c][k]];
          std::rotate(t.begin(), std::min_element(t.begin(), t.end()), t.end()); // keeps the turn
          triangles.push_back({t, m.cell_region[c]});
        }
      std::sort(triangles.begin(), triangles.end());
      for (const auto &e : m.boundary_edges)
        {
          std::array<Point, 2> ends{m.vertices[e.vertex[0]], m.vertices[e.vertex[1]]};
          std::sort(ends.begin(), ends.end());
          edges.push_back({ends, e.physical_tag});
        }
      std::sort(edges.begin(), edges.end());
    }
  };

  void expect_same(const mesh::Mesh &a, const mesh::Mesh &b, const std::string &what)
  {
    const Canonical ca(a), cb(b);
    EXPECT_EQ(ca.vertices, cb.vertices) << what; // the same doubles
    EXPECT_EQ(ca.triangles, cb.triangles) << what;
    EXPECT_EQ(ca.edges, cb.edges) << what;
    EXPECT_EQ(a.surface_tags, b.surface_tags) << what;
    EXPECT_EQ(a.curve_tags, b.curve_tags) << what;
  }

  std::string error_of(const std::string &file)
  {
    try
      {
        mesh::read_gmsh(file, 1.0);
      }
    catch (const mesh::MeshError &e)
      {
        return e.what();
      }
    return "";
  }
} // namespace

TEST(GmshReader, ReadsTheSquareAsItsFileSaysInEveryFormat)
{
  // square.msh: 4 x 4 structured triangles of the unit square (square.geo): 9
  // nodes, 8 triangles counter-clockwise, 2 edges on each of the 4 named sides.
  const auto ascii = mesh::read_gmsh(data + "/square.msh", 1.0);
  EXPECT_EQ(ascii.vertices.size(), 9u);
  EXPECT_EQ(ascii.triangles.size(), 8u);
  EXPECT_EQ(ascii.boundary_edges.size(), 8u);
  EXPECT_EQ(ascii.surface_tags.at("body"), 1);
  for (const char *side : {"left", "right", "bottom", "top"})
    EXPECT_EQ(ascii.curve_tags.count(side), 1u) << side;
  double area = 0;
  for (const auto &t : ascii.triangles)
    {
      const auto &a = ascii.vertices[t[0]], &b = ascii.vertices[t[1]], &c = ascii.vertices[t[2]];
      const double twice = (b[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (b[1] - a[1]);
      EXPECT_GT(twice, 0); // counter-clockwise
      area += 0.5 * twice;
    }
  EXPECT_NEAR(area, 1.0, 1e-12);

  const std::string dir = scratch();
  expect_same(ascii, mesh::read_gmsh(rewrite(data + "/square.msh", dir + "/b41.msh", 4.1, true), 1.0),
              "binary 4.1");
  expect_same(ascii, mesh::read_gmsh(rewrite(data + "/square.msh", dir + "/a22.msh", 2.2, false), 1.0),
              "ASCII 2.2");
  // Length unit: millimetres.
  const auto mm = mesh::read_gmsh(data + "/square.msh", 1e-3);
  for (std::size_t v = 0; v < mm.vertices.size(); ++v)
    EXPECT_DOUBLE_EQ(mm.vertices[v][0], 1e-3 * ascii.vertices[v][0]);
  std::filesystem::remove_all(dir);
}

TEST(GmshReader, ACurveInTwoPhysicalGroupsBoundsInBoth)
{
  // The square's top side is also "load": its 2 edges appear under both tags.
  const std::string dir = scratch();
  {
    std::ifstream in(data + "/square.geo");
    std::ofstream out(dir + "/two_groups.geo");
    out << in.rdbuf() << "\nPhysical Curve(\"load\") = {3};\n";
  }
  const auto msh  = mesh::mesh_geo_file(dir + "/two_groups.geo", dir + "/cache");
  const auto mesh = mesh::read_gmsh(msh, 1.0);
  std::map<int, int> edges_of;
  for (const auto &e : mesh.boundary_edges)
    ++edges_of[e.physical_tag];
  EXPECT_EQ(edges_of[mesh.curve_tags.at("top")], 2);
  EXPECT_EQ(edges_of[mesh.curve_tags.at("load")], 2);
  EXPECT_EQ(mesh.boundary_edges.size(), 10u);
  // A 2.2 file stores such a line once per group (Gmsh reads two elements back):
  // still one edge per group.
  expect_same(mesh, mesh::read_gmsh(rewrite(msh, dir + "/two_groups22.msh", 2.2, false), 1.0),
              "ASCII 2.2, a curve in two groups");
  std::filesystem::remove_all(dir);
}

TEST(GmshReader, MeshesAGeoInProcessWithItsParameters)
{
  // square.geo with its transfinite count a DefineConstant: n points per side
  // give (n - 1)^2 squares, 2 (n - 1)^2 triangles.
  const std::string dir = scratch();
  {
    std::ifstream in(data + "/square.geo");
    std::stringstream text;
    text << in.rdbuf();
    std::string geo = text.str();
    const std::string fixed = "Transfinite Curve{1, 2, 3, 4} = 3;";
    ASSERT_NE(geo.find(fixed), std::string::npos);
    geo.replace(geo.find(fixed), fixed.size(),
                "DefineConstant[ n = {3} ];\nTransfinite Curve{1, 2, 3, 4} = n;");
    std::ofstream(dir + "/square_n.geo") << geo;
  }
  // With n = 6 first: a parameter must not stay for the next .geo of the process
  // (Gmsh keeps -setnumber values; cfm defines them ahead of the file instead).
  const auto six = mesh::read_gmsh(
    mesh::mesh_geo_file(dir + "/square_n.geo", dir + "/cache", {{"n", 6}}), 1.0);
  const auto three = mesh::read_gmsh(mesh::mesh_geo_file(dir + "/square_n.geo", dir + "/cache"), 1.0);
  EXPECT_EQ(three.triangles.size(), 8u);
  EXPECT_EQ(six.triangles.size(), 50u);
  // A geometry Gmsh cannot read: its own message, with the file's name.
  std::ofstream(dir + "/broken.geo") << "Point(1) = {0, 0, 0};\nLine(1) = {1, 2};\n";
  try
    {
      mesh::mesh_geo_file(dir + "/broken.geo", dir + "/cache");
      FAIL() << "a curve to a missing point must be refused";
    }
  catch (const mesh::MeshError &e)
    {
      const std::string what = e.what();
      EXPECT_NE(what.find("broken.geo"), std::string::npos) << what;
      EXPECT_NE(what.find("Unknown control point 2"), std::string::npos) << what;
    }
  std::filesystem::remove_all(dir);
}

TEST(GmshReader, RefusesWhatCfmCannotUseAndNamesTheFile)
{
  EXPECT_NE(error_of(data + "/nothing.msh").find("cannot open mesh file"), std::string::npos);
  // A failed read leaves the next one unaffected (each read has its own Gmsh).
  EXPECT_NE(error_of(data + "/square_truncated.msh").find("Gmsh cannot read it"), std::string::npos);
  EXPECT_EQ(error_of(data + "/square.msh"), "");
  EXPECT_NE(error_of(data + "/square_quads.msh").find("element type 3 (Quadrilateral 4"),
            std::string::npos);
  EXPECT_NE(error_of(data + "/square_inverted.msh").find("is inverted"), std::string::npos);
  EXPECT_NE(error_of(data + "/square_z.msh").find("node 9: a node at (0.5, 0.5) has z = 0.01"),
            std::string::npos);
  EXPECT_NE(error_of(data + "/square_duplicate_node.msh").find("nodes 9 and 10: two distinct nodes"),
            std::string::npos);
  EXPECT_NE(error_of(data + "/square_duplicate_name.msh").find("two physical curves are named 'left'"),
            std::string::npos);
}
