// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// Verification: results do not depend on how the mesh file numbers its geometry
// (issue 8). The default scene's Delaunay mesh is read once and renumbered three
// ways -- nodes renumbered, the element and line lists shuffled (lines also
// reversed), the vertices of each triangle rotated -- and each copy runs the
// scene through crack initiation and growth (40 us, ~90 broken points). The model
// is canonical, so the energies, counts and every displacement must be bitwise
// equal: any tolerance would hide the chaotic divergence that made the default
// scene break 230 points in one numbering and 71 in another.
#include <cfm/dynamics/explicit_solver.h>
#include <cfm/io/scene.h>
#include <cfm/mesh/mesh.h>
#include <cfm/model/model.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <numeric>
#include <random>

using namespace cfm;

namespace
{
  struct Result
  {
    dynamics::Measurements last;
    std::vector<double>    u;
  };

  const char *const scene_file = CFM_SOURCE_DIR "/prm/slit_plate.prm";

  Result run(const std::string &output, const mesh::Mesh &mesh)
  {
    auto                     scene = io::read_scene(scene_file, output); // (settings move only)
    const auto               model = model::build_model(mesh, scene.model);
    dynamics::ExplicitSolver solver(model, std::move(scene.solver));
    const auto               steps = std::size_t(40e-6 / solver.time_step());
    for (std::size_t n = 0; n <= steps; ++n)
      solver.step(n % 500 == 0 || n == steps);
    return {solver.measurements(), solver.displacement()};
  }

  mesh::Mesh renumber_nodes(const mesh::Mesh &in, std::mt19937 &rng)
  {
    std::vector<unsigned> to(in.vertices.size());
    std::iota(to.begin(), to.end(), 0u);
    std::shuffle(to.begin(), to.end(), rng);
    mesh::Mesh out = in;
    for (std::size_t v = 0; v < in.vertices.size(); ++v)
      out.vertices[to[v]] = in.vertices[v];
    for (auto &t : out.triangles)
      for (auto &v : t)
        v = to[v];
    for (auto &e : out.boundary_edges)
      for (auto &v : e.vertex)
        v = to[v];
    return out;
  }

  mesh::Mesh shuffle_elements(const mesh::Mesh &in, std::mt19937 &rng)
  {
    std::vector<unsigned> order(in.triangles.size());
    std::iota(order.begin(), order.end(), 0u);
    std::shuffle(order.begin(), order.end(), rng);
    mesh::Mesh out = in;
    for (std::size_t c = 0; c < order.size(); ++c)
      {
        out.triangles[c]   = in.triangles[order[c]];
        out.cell_region[c] = in.cell_region[order[c]];
      }
    std::shuffle(out.boundary_edges.begin(), out.boundary_edges.end(), rng);
    for (auto &e : out.boundary_edges)
      if (rng() % 2)
        std::swap(e.vertex[0], e.vertex[1]);
    return out;
  }

  mesh::Mesh rotate_vertices(const mesh::Mesh &in, std::mt19937 &rng)
  {
    mesh::Mesh out = in;
    for (auto &t : out.triangles)
      std::rotate(t.begin(), t.begin() + rng() % 3, t.end());
    return out;
  }

  void expect_bitwise_equal(const Result &a, const Result &b, const char *what)
  {
    const auto &x = a.last, &y = b.last;
    EXPECT_EQ(x.broken, y.broken) << what;
    EXPECT_EQ(x.damaged, y.damaged) << what;
    EXPECT_EQ(x.kinetic, y.kinetic) << what;
    EXPECT_EQ(x.bulk_elastic, y.bulk_elastic) << what;
    EXPECT_EQ(x.interface_elastic, y.interface_elastic) << what;
    EXPECT_EQ(x.interface_dissipated, y.interface_dissipated) << what;
    EXPECT_EQ(x.external_work, y.external_work) << what;
    EXPECT_EQ(x.energy_error, y.energy_error) << what;
    ASSERT_EQ(a.u.size(), b.u.size()) << what;
    std::size_t differ = 0;
    for (std::size_t i = 0; i < a.u.size(); ++i)
      differ += a.u[i] != b.u[i];
    EXPECT_EQ(differ, 0u) << what << ": displacement dofs that differ";
  }
} // namespace

TEST(Numbering, RenumberedShuffledRotatedMeshesGiveBitwiseEqualResults)
{
  const auto out   = std::filesystem::temp_directory_path() / "cfm-numbering-test";
  const auto run_dir = (out / "run").string();
  const auto scene = io::read_scene(scene_file, run_dir);
  const auto msh   = mesh::mesh_geo_file(scene.mesh_file, (out / "cache").string());
  const auto mesh  = mesh::read_gmsh(msh, scene.length_unit);
  std::mt19937 rng(2026);

  const Result reference = run(run_dir, mesh);
  std::printf("reference: %zu broken, %zu damaged, energy error %.3g\n", reference.last.broken,
              reference.last.damaged, reference.last.energy_error);
  // The run must be past crack initiation for the comparison to mean something
  // (26 points are pre-cracked along the slit).
  EXPECT_GT(reference.last.broken, 40u);
  expect_bitwise_equal(reference, run(run_dir, renumber_nodes(mesh, rng)), "nodes renumbered");
  expect_bitwise_equal(reference, run(run_dir, shuffle_elements(mesh, rng)), "elements shuffled");
  expect_bitwise_equal(reference, run(run_dir, rotate_vertices(mesh, rng)), "vertices rotated");
  std::filesystem::remove_all(out);
}
