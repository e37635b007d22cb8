// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// Checkpoint and restart (issue 11, item 5), the solver's part: a solver saved at
// 40 % of a run and loaded into a fresh solver of the same model continues bit for
// bit as the uninterrupted one, through fracture, contact between the fragments
// and a tool. The run is chosen so that all of it happens after the save: the
// block is crushed by a platen, interfaces break and are handed to contact,
// fragments touch, friction works.
#include "../support/run_helpers.h"
#include "../support/test_meshes.h"

#include <cfm/io/checkpoint_file.h>

#include <gtest/gtest.h>
#include <mpi.h>

#include <cmath>
#include <cstring>
#include <filesystem>

using namespace cfm;

namespace
{
  /// The checkpoint file goes through MPI-IO: MPI on one rank for these tests.
  struct OneRank : ::testing::Environment
  {
    void SetUp() override
    {
      int started = 0;
      MPI_Initialized(&started);
      if (!started)
        MPI_Init(nullptr, nullptr);
    }
    void TearDown() override { MPI_Finalize(); }
  };
  [[maybe_unused]] auto *const one_rank = ::testing::AddGlobalTestEnvironment(new OneRank);

  constexpr double E = 50e9, nu = 0.25, rho = 2650, W = 0.02, H = 0.04, thickness = 0.01;
  constexpr unsigned nx = 12, ny = 24;

  model::Model block()
  {
    model::ModelSpec spec;
    spec.thickness = thickness;
    spec.regions   = {test::region("body", model::RegionType::breakable, E, nu, rho)};
    const double h = W / nx;
    // Springs 20 E / h (the bulk's compliance dominates), a granite's strengths.
    spec.interface_materials = {
      {"body", "body", test::cfm_law(20 * E / h, 8 * E / h, 8e6, 25e6, 30, 40)}};
    return model::build_model(test::rectangle(nx, ny, W, H, true), spec);
  }

  dynamics::SolverSettings crushing(const double end_time)
  {
    dynamics::SolverSettings s;
    s.end_time               = end_time;
    s.contact                = true;
    s.contact_stiffness      = 10 * E * thickness;
    s.contact_friction_angle = 0.5; // rad
    s.contact_damping        = 0.1;
    s.boundary_conditions.push_back(test::condition("bottom", dynamics::BoundaryKind::displacement, "", "0"));
    dynamics::ToolSettings platen;
    platen.name   = "platen";
    platen.motion = dynamics::ToolMotion::velocity;
    platen.velocity[1].emplace("-8"); // [m/s]: 200 /s, the block crushes in ~10 us
    platen.vertices = {{-0.01, H}, {W + 0.01, H}, {W + 0.01, H + 0.01}, {-0.01, H + 0.01}};
    s.tools.push_back(std::move(platen));
    return s;
  }

  void run(dynamics::ExplicitSolver &solver, const std::size_t steps)
  {
    for (std::size_t n = 0; n < steps; ++n)
      solver.step(n % 10 == 9 || n + 1 == steps);
  }

  bool same_bits(const std::vector<double> &a, const std::vector<double> &b)
  {
    return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
  }
} // namespace

TEST(Checkpoint, ARestartedSolverContinuesBitForBitThroughFractureAndContact)
{
  const auto   model    = block();
  const double end_time = 40e-6;
  dynamics::ExplicitSolver whole(model, crushing(end_time));
  const auto   steps = std::size_t(end_time / whole.time_step());
  const auto   saved_at = std::size_t(0.4 * steps);

  // Saved at 40 % into a checkpoint file, loaded from it into a fresh solver.
  dynamics::ExplicitSolver first(model, crushing(end_time));
  run(first, saved_at);
  const auto         broken_at_save = first.measurements().broken;
  io::StateArchive   save(io::StateArchive::Mode::save);
  first.checkpoint(save);
  const auto file = (std::filesystem::temp_directory_path() / "cfm_checkpoint_test.h5").string();
  io::write_checkpoint(file, save, MPI_COMM_WORLD);
  auto load = io::read_checkpoint(file, MPI_COMM_WORLD);
  std::filesystem::remove(file);
  EXPECT_EQ(load.items().size(), save.items().size());
  dynamics::ExplicitSolver restarted(model, crushing(end_time));
  restarted.checkpoint(load);
  run(restarted, steps - saved_at);

  run(whole, saved_at);
  run(whole, steps - saved_at);

  const auto &a = whole.measurements(), &b = restarted.measurements();
  test::report("%zu steps, saved at %zu: broken %zu at the save, %zu at the end; contact "
               "searches %zu, active pairs %zu, friction work %.3g J; %zu items saved",
               steps, saved_at, broken_at_save, a.broken, whole.contact_statistics()->searches,
               whole.contact_statistics()->active, whole.contact_statistics()->friction_work,
               save.items().size());
  // The run is not trivial after the save: interfaces break, fragments touch.
  EXPECT_GT(a.broken, broken_at_save + 20);
  EXPECT_GT(whole.contact_statistics()->active, 0u);
  EXPECT_GT(whole.contact_statistics()->friction_work, 0.0);

  EXPECT_TRUE(same_bits(whole.displacement(), restarted.displacement()));
  EXPECT_TRUE(same_bits(whole.velocity(), restarted.velocity()));
  EXPECT_EQ(whole.steps_done(), restarted.steps_done());
  std::size_t history_differs = 0;
  for (std::size_t p = 0; p < model.n_interface_points; ++p)
    {
      const auto ha = whole.history(p), hb = restarted.history(p);
      history_differs += ha.broken != hb.broken ||
                         std::memcmp(&ha.dissipated, &hb.dissipated, sizeof(double)) != 0 ||
                         std::memcmp(ha.field, hb.field, sizeof ha.field) != 0;
    }
  EXPECT_EQ(history_differs, 0u);
  // Measurements: the same numbers, to the bit.
  for (const auto &[x, y] : std::vector<std::pair<double, double>>{
         {a.external_work, b.external_work},
         {a.bulk_elastic, b.bulk_elastic},
         {a.interface_elastic, b.interface_elastic},
         {a.contact_elastic, b.contact_elastic},
         {a.kinetic, b.kinetic},
         {a.interface_dissipated, b.interface_dissipated},
         {a.damping_dissipated, b.damping_dissipated},
         {a.energy_error, b.energy_error},
         {a.tool_force[0][1], b.tool_force[0][1]},
         {a.tool_work[0], b.tool_work[0]},
         {a.boundary_force[0][1], b.boundary_force[0][1]}})
    EXPECT_EQ(std::memcmp(&x, &y, sizeof x), 0) << x << " against " << y;
  EXPECT_EQ(a.broken, b.broken);
  EXPECT_EQ(whole.contact_statistics()->searches, restarted.contact_statistics()->searches);
  EXPECT_EQ(whole.contact_statistics()->active, restarted.contact_statistics()->active);
}

TEST(Checkpoint, LoadingAnotherModelsStateFailsWithAReason)
{
  const auto model = block();
  dynamics::ExplicitSolver first(model, crushing(10e-6));
  run(first, 5);
  io::StateArchive save(io::StateArchive::Mode::save);
  first.checkpoint(save);

  model::ModelSpec spec;
  spec.thickness = thickness;
  spec.regions   = {test::region("body", model::RegionType::breakable, E, nu, rho)};
  spec.interface_materials = {{"body", "body", test::cfm_law(1e14, 1e14, 8e6, 25e6, 30, 40)}};
  const auto other = model::build_model(test::rectangle(nx, ny + 2, W, H, true), spec);
  dynamics::ExplicitSolver solver(other, crushing(10e-6));
  io::StateArchive         load(io::StateArchive::Mode::load);
  load.items() = save.items();
  try
    {
      solver.checkpoint(load);
      FAIL() << "a checkpoint of another mesh loaded";
    }
  catch (const std::runtime_error &e)
    {
      EXPECT_NE(std::string(e.what()).find("number of nodes"), std::string::npos) << e.what();
    }
}
