// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// Measurements as an extension point (issue 9): a monitor is one file that
// registers itself. This file registers one ("probe": a boundary's force times a
// factor, with two parameters) and checks that a scene lists it, passes it its
// parameters, refuses bad names and values with the file and entry, and that the
// built-in monitors report what the solver measured.
#include <cfm/dynamics/explicit_solver.h>
#include <cfm/io/scene.h>
#include <cfm/mesh/mesh.h>
#include <cfm/model/model.h>
#include <cfm/monitors/monitor.h>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

using namespace cfm;

namespace
{
  class Probe : public monitors::Monitor
  {
  public:
    explicit Probe(const monitors::Setup &s)
      : scale(s.number("Scale")), boundary(s.curve("probe", "Boundary"))
    {
    }
    std::vector<std::string> columns() const override { return {"probe_N"}; }
    void measure(const monitors::State &s, std::vector<double> &row) override
    {
      row.push_back(scale * s.measurements.boundary_force[boundary][0]);
      ++calls;
    }
    void summarize(monitors::SummaryEntries &out) const override
    {
      out.emplace_back("probe", "{\"calls\": " + std::to_string(calls) + "}");
    }
    void checkpoint(io::StateArchive &a) override { a.value("calls", calls); }
    double      scale;
    std::size_t boundary, calls = 0;
  };
} // namespace

CFM_REGISTER_MONITOR(probe,
                     {"probe",
                      "A test monitor: Scale x the x force on a boundary.",
                      false,
                      {{"Scale", "1", "double", "factor"},
                       {"Boundary", "right", "anything", "a physical curve"}},
                      [](const cfm::monitors::Setup &s) { return std::make_unique<Probe>(s); }})

namespace
{
  const std::string mesh_file = CFM_SOURCE_DIR "/tests/scenes/data/square.msh";

  std::string write_scene(const std::string &name, const std::string &output_block,
                          const std::string &extra = "")
  {
    const auto dir = std::filesystem::temp_directory_path() / "cfm-monitors-test";
    std::filesystem::create_directories(dir);
    const auto file = (dir / (name + ".prm")).string();
    std::ofstream(file) << "subsection Simulation\n  set End time [s] = 2e-6\nend\n"
                           "subsection Mesh\n  set File = " << mesh_file << "\nend\n"
                           "subsection Region body\n  set Young's modulus [GPa] = 10\nend\n"
                           "subsection Interface body-body\n"
                           "  set Normal stiffness [MPa/mm] = 1e5\n"
                           "  set Shear stiffness [MPa/mm]  = 1e5\n"
                           "  set Tensile strength [MPa]    = 5\n"
                           "  set Cohesion [MPa]            = 5\n"
                           "  set Fracture energy [J/m^2]   = 50\nend\n"
                           "subsection Boundary left\n  set Type = fixed\nend\n"
                           "subsection Boundary right\n  set Type = velocity\n  set x = 0.1\nend\n"
                           "subsection Output\n" << output_block << "end\n" << extra;
    return file;
  }

  std::string error_of(const std::string &file)
  {
    try
      {
        io::read_scene(file, "/tmp/cfm-monitors-test/out");
      }
    catch (const io::InputError &e)
      {
        return e.what();
      }
    return "";
  }
} // namespace

TEST(Monitors, RegistryListsEveryMonitorAndTheDefaults)
{
  EXPECT_EQ(monitors::monitor_names(),
            "boundary forces, brazilian, compression, crack tip, energy, failure modes, fragments, joint "
            "shear, law fields, probe, quasi-static, tool forces");
  EXPECT_EQ(monitors::default_monitor_list(), "energy, boundary forces, law fields, tool forces");
}

TEST(Monitors, SceneListsThemInOrderWithTheirParameters)
{
  const auto file  = write_scene("listed", "  set Monitors = probe, energy\n",
                                 "subsection Monitor probe\n  set Scale = 2\nend\n");
  auto       scene = io::read_scene(file, "/tmp/cfm-monitors-test/out");
  ASSERT_EQ(scene.monitors.size(), 2u);
  EXPECT_EQ(scene.monitors[0].name, "probe");
  EXPECT_EQ(scene.monitors[0].values.at("Scale"), "2");
  EXPECT_EQ(scene.monitors[0].values.at("Boundary"), "right"); // the default
  EXPECT_EQ(scene.monitors[1].name, "energy");
  EXPECT_NE(scene.used_parameters.find("= probe, energy"), std::string::npos);

  // Built and fed: the probe reports 2 x the right boundary's x force, the energy
  // monitor the solver's balance, each at every measurement.
  const auto mesh  = mesh::read_gmsh(mesh_file, 1.0);
  const auto model = model::build_model(mesh, scene.model);
  const std::vector<std::string> tools;
  std::vector<std::unique_ptr<monitors::Monitor>> list;
  for (const auto &r : scene.monitors)
    list.push_back(monitors::find_monitor(r.name)->create(
      {model, tools, scene.model.thickness, r.values, file}));
  EXPECT_EQ(list[0]->columns(), std::vector<std::string>{"probe_N"});
  EXPECT_EQ(list[1]->columns().size(), 11u); // absorbed_J the last
  dynamics::ExplicitSolver solver(model, std::move(scene.solver));
  std::size_t right = 0;
  while (model.boundaries[right].name != "right")
    ++right;
  for (int n = 0; n < 50; ++n)
    {
      solver.step(n % 10 == 9);
      if (n % 10 != 9)
        continue;
      const auto         &m = solver.measurements();
      std::vector<double> row;
      for (auto &mon : list)
        mon->measure({model, solver, m}, row);
      ASSERT_EQ(row.size(), 12u);
      EXPECT_EQ(row[0], 2 * m.boundary_force[right][0]);
      EXPECT_EQ(row[1], m.external_work + m.initial_energy);
      EXPECT_EQ(row[7], m.energy_error);
    }
  EXPECT_NE(solver.measurements().boundary_force[right][0], 0.0); // a real force
  monitors::SummaryEntries summary;
  for (auto &mon : list)
    mon->summarize(summary);
  ASSERT_EQ(summary.size(), 3u); // probe, energy, interfaces
  EXPECT_EQ(summary[0].second, "{\"calls\": 5}");
}

TEST(Monitors, BadNamesAndValuesNameTheFileAndEntry)
{
  auto e = error_of(write_scene("unknown", "  set Monitors = energy, strain gauge\n"));
  EXPECT_NE(e.find("unknown.prm"), std::string::npos) << e;
  EXPECT_NE(e.find("entry 'Monitors': 'strain gauge' is not a monitor; allowed: boundary "
                   "forces, brazilian, compression, crack tip, energy, failure modes, "
                   "fragments, joint shear, law fields, probe, quasi-static, tool forces"),
            std::string::npos)
    << e;
  e = error_of(write_scene("twice", "  set Monitors = energy, energy\n"));
  EXPECT_NE(e.find("'energy' is listed twice"), std::string::npos) << e;
  e = error_of(write_scene("value", "  set Monitors = probe\n",
                           "subsection Monitor probe\n  set Scale = abc\nend\n"));
  EXPECT_NE(e.find("value.prm"), std::string::npos) << e;
  EXPECT_NE(e.find("Scale"), std::string::npos) << e;
  // A monitor's own check at setup, through Setup::fail.
  auto        scene = io::read_scene(write_scene("curve", "  set Monitors = probe\n",
                                                 "subsection Monitor probe\n  set Boundary = nowhere\nend\n"),
                                     "/tmp/cfm-monitors-test/out");
  const auto  model = model::build_model(mesh::read_gmsh(mesh_file, 1.0), scene.model);
  const std::vector<std::string> tools;
  try
    {
      monitors::find_monitor("probe")->create({model, tools, 1.0, scene.monitors[0].values, "curve.prm"});
      ADD_FAILURE() << "no error for an unknown boundary";
    }
  catch (const io::InputError &x)
    {
      EXPECT_NE(std::string(x.what()).find("'curve.prm', subsection 'Monitor probe', entry "
                                           "'Boundary': 'nowhere' is not a physical curve"),
                std::string::npos)
        << x.what();
    }
}
