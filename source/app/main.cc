// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// The solver executable behind the ./cfm wrapper:
//   cfm-solver run SCENE.prm [--output DIR] [--quiet] [--strict] [--restart DIR]
//   cfm-solver --help-parameters
//   cfm-solver mesh-stats MESH.msh|.geo [--unit mm]
// Exit codes: 0 success; 2 bad input (found before the run: nothing written; an
// expression that turns NaN during the run: the output so far, status
// "bad_input"); 3 the run went unstable; 130 interrupted (SIGINT/SIGTERM): the
// current step finished, the output closed, status "interrupted".
#include <cfm/calibration/calibrate.h>
#include <cfm/dynamics/energy_locator.h>
#include <cfm/dynamics/energy_monitor.h>
#include <cfm/dynamics/explicit_solver.h>
#include <cfm/dynamics/prestress.h>
#include <cfm/dynamics/parallel.h>
#include <cfm/dynamics/printing.h>
#include <cfm/io/checkpoint_file.h>
#include <cfm/io/checks.h>
#include <cfm/io/output.h>
#include <cfm/io/picture.h>
#include <cfm/io/scene.h>
#include <cfm/mesh/distributed.h>
#include <cfm/mesh/mesh.h>
#include <cfm/model/fields.h>
#include <cfm/model/distributed_model.h>
#include <cfm/model/model.h>
#include <cfm/mesh/particles.h>
#include <cfm/monitors/monitor.h>
#include <cfm/scenes/reproduce.h>

#include <mpi.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <optional>
#include <type_traits>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <numeric>
#include <omp.h>
#include <sstream>
#include <thread>

namespace cfm::app
{
  int bench(bool quick, int only_mesh, const std::string &output);
  int bench_scaling(double target_cells, const std::string &output);
  int bench_ranks(const std::string &output);
  int params(const std::string &rock_prm, std::string output);
  int law_tool(const std::vector<std::string> &args);
}

namespace
{
  using Clock = std::chrono::steady_clock;

  int usage()
  {
    std::cerr << "usage: cfm run SCENE.prm [--output DIR] [--quiet] [--strict] [--set 'Path/Entry = value' ...]\n"
                 "                      [--restart DIR]  (continue from DIR/checkpoint.h5)\n"
                 "       cfm run --help-parameters\n"
                 "       cfm mesh-stats MESH.(msh|geo) [--unit m|cm|mm|um] [--particles D_L [--seed N]]\n"
                 "       cfm reproduce R1|R2|R5 [--quick] [--output DIR] [--prm-dir DIR]\n"
                 "       cfm params ROCK.prm [--output DIR]\n"
                 "       cfm law SCENE.prm --path PATH.csv [--interface A-B] [--steps N] [--output DIR]\n"
                 "       cfm calibrate CALIBRATION.prm [--output DIR] | --help-parameters\n"
                 "       cfm bench [--quick] | cfm bench --scaling [CELLS]\n";
    return 2;
  }

  /// Set by SIGINT, SIGTERM or SIGUSR1; the time loop finishes its step, agrees
  /// across ranks and stops cleanly. A second Ctrl-C ends the process at once
  /// (the SIGINT handler resets itself). SIGUSR1 is what ./cfm run -n sends: Open
  /// MPI's mpirun forwards it to the ranks at once, whereas on Ctrl-C it sends
  /// SIGTERM after odls_base_sigkill_timeout (1 s) and SIGKILL as long again later.
  volatile std::sig_atomic_t interrupt_signal = 0;

  extern "C" void on_interrupt(const int signal) { interrupt_signal = signal; }

  void install_interrupt_handler()
  {
    struct sigaction action = {};
    action.sa_handler       = on_interrupt;
    sigemptyset(&action.sa_mask);
    sigaction(SIGTERM, &action, nullptr);
    sigaction(SIGUSR1, &action, nullptr);
    action.sa_flags = SA_RESETHAND;
    sigaction(SIGINT, &action, nullptr);
  }

  /// Whether the progress line may redraw itself ('\r', erase to end of line).
  /// Under an MPI launcher a rank's stdout is a pseudo-terminal even when the
  /// launcher's own output goes to a file (Open MPI), so isatty says nothing: the
  /// ./cfm wrapper, which sees the real stdout, passes CFM_STDOUT_IS_TERMINAL.
  bool progress_redraws()
  {
    if (const char *told = std::getenv("CFM_STDOUT_IS_TERMINAL"))
      return std::string(told) == "1";
    for (const char *launcher : {"OMPI_COMM_WORLD_SIZE", "PMI_RANK", "PMIX_RANK", "MPI_LOCALRANKID"})
      if (std::getenv(launcher))
        return false;
    const char *term = std::getenv("TERM");
    return isatty(STDOUT_FILENO) && !(term && std::string(term) == "dumb");
  }

  std::string format_duration(double s)
  {
    char buf[32];
    if (!std::isfinite(s) || s < 0)
      return "--";
    if (s < 60)
      std::snprintf(buf, sizeof buf, "%.0fs", s);
    else if (s < 3600)
      std::snprintf(buf, sizeof buf, "%dm%02ds", int(s) / 60, int(s) % 60);
    else
      std::snprintf(buf, sizeof buf, "%dh%02dm", int(s) / 3600, (int(s) % 3600) / 60);
    return buf;
  }

  void print_statistics(const cfm::mesh::MeshStatistics &s, std::size_t interface_points,
                        double length_unit, std::ostream &out, const char *points_note = "")
  {
    char buf[512];
    std::snprintf(buf, sizeof buf,
                  "mesh: %zu cells, %zu vertices, %zu interface points%s; edge min/mean/max "
                  "%.4g/%.4g/%.4g (mesh units); smallest angle %.1f deg\n",
                  s.cells, s.vertices, interface_points, points_note, s.edge_min / length_unit,
                  s.edge_mean / length_unit, s.edge_max / length_unit, s.smallest_angle_deg);
    out << buf;
  }

  /// One line of the edge-orientation figure (mesh.h): the largest harmonic and
  /// its order, the share on the 6-fold pattern beside the isotropic 1/3.
  std::string orientation_line(const cfm::mesh::OrientationStatistics &o)
  {
    char buf[320];
    std::snprintf(buf, sizeof buf,
                  "anisotropy %.3f (k = %d; harmonics k = 2/4/6/8: %.3f/%.3f/%.3f/%.3f; random "
                  "directions ~%.3f), %.0f %% within +-10 deg of %.0f/%.0f/%.0f deg (isotropic: "
                  "33 %%), %zu edges",
                  o.anisotropy, o.order, o.harmonic[0], o.harmonic[1], o.harmonic[2],
                  o.harmonic[3], o.noise(), 100 * o.lattice_share, o.lattice_direction_deg,
                  o.lattice_direction_deg + 60, o.lattice_direction_deg + 120, o.edges);
    return buf;
  }

  /// What an anisotropic figure means, for the warning.
  std::string orientation_warning(const cfm::mesh::OrientationStatistics &o)
  {
    char buf[200];
    std::snprintf(buf, sizeof buf, "the edge directions are anisotropic (figure %.3f > %.2f, k = %d): ",
                  o.anisotropy, cfm::mesh::anisotropy_threshold, o.order);
    return buf + std::string("cracks tend to follow the mesh lines; use Mesh.Algorithm = 5 "
                             "(Delaunay) in the .geo or the particle generator");
  }

  std::string resolve_mesh(const std::string &file, const std::string &cache,
                           const std::vector<std::pair<std::string, double>> &parameters = {})
  {
    if (std::filesystem::path(file).extension() == ".geo")
      return cfm::mesh::mesh_geo_file(file, cache, parameters);
    return file;
  }

  /// The outline of a tool given as a physical curve: its line elements, chained
  /// (a closed loop made counter-clockwise), taken out of the mesh so that the
  /// model does not see them. The curve must not touch the triangles.
  std::vector<std::array<double, 2>> take_tool_curve(cfm::mesh::Mesh &mesh, const std::string &tool,
                                                     const std::string &curve, bool &closed_out,
                                                     const std::string &prm_file)
  {
    const std::string where = "'" + prm_file + "', subsection 'Tool " + tool + "', entry 'Curve': ";
    const auto        tag   = mesh.curve_tags.find(curve);
    if (tag == mesh.curve_tags.end())
      throw cfm::io::InputError(where + "'" + curve + "' is not a physical curve of the mesh");
    std::vector<std::array<unsigned, 2>> lines;
    std::vector<cfm::mesh::BoundaryEdge> rest;
    for (const auto &e : mesh.boundary_edges)
      if (e.physical_tag == tag->second)
        lines.push_back({e.vertex[0], e.vertex[1]});
      else
        rest.push_back(e);
    std::vector<unsigned char> on_triangle(mesh.vertices.size(), 0);
    for (const auto &t : mesh.triangles)
      for (const unsigned v : t)
        on_triangle[v] = 1;
    for (const auto &l : lines)
      if (on_triangle[l[0]] || on_triangle[l[1]])
        throw cfm::io::InputError(where + "curve '" + curve + "' touches the mesh's triangles; a tool "
                             "must be separate geometry (not part of a meshed surface)");
    // Chain: from the line whose first vertex ends no other line (open), or any.
    std::map<unsigned, std::size_t> starting;
    std::map<unsigned, int>         ending;
    for (std::size_t i = 0; i < lines.size(); ++i)
      starting[lines[i][0]] = i, ++ending[lines[i][1]];
    std::size_t first = 0;
    for (std::size_t i = 0; i < lines.size(); ++i)
      if (!ending.count(lines[i][0]))
        first = i;
    std::vector<std::array<double, 2>> outline;
    std::vector<unsigned char>         used(lines.size(), 0);
    std::size_t                        i = first;
    outline.push_back(mesh.vertices[lines[i][0]]);
    bool closed = false;
    while (true)
      {
        used[i] = 1;
        const unsigned next = lines[i][1];
        if (next == lines[first][0])
          {
            closed = true;
            break;
          }
        outline.push_back(mesh.vertices[next]);
        const auto it = starting.find(next);
        if (it == starting.end() || used[it->second])
          break;
        i = it->second;
      }
    if (std::count(used.begin(), used.end(), 1) != std::ptrdiff_t(lines.size()) || lines.empty())
      throw cfm::io::InputError(where + "curve '" + curve + "' is not one chain of lines (split it into "
                           "one tool per piece, or orient its lines the same way)");
    if (closed && cfm::dynamics::twice_signed_area(outline) < 0)
      std::reverse(outline.begin(), outline.end());
    mesh.boundary_edges = std::move(rest);
    mesh.curve_tags.erase(tag);
    closed_out = closed;
    return outline;
  }

  /// What the run measured of a rate law at its step (laws/rate_step_check.h).
  struct RateCheckRecord
  {
    std::string interface, law;
    bool        automatic = false, passed = false;
    double      rate_time = 0, dt = 0, worst = 0, seconds = 0;
    std::string text; ///< the log line
  };

  /// Every rate-dependent interface law checked at the run's step dt; `auto`
  /// response times replaced in model.laws by the smallest that passes. A law the
  /// step cannot integrate is a warning with the numbers measured (it is not refused:
  /// the user may want Eq 8-3 literally, at a smaller step).
  std::vector<RateCheckRecord> rate_time_checks(cfm::model::Model &model, const double dt,
                                                const std::string &prm_file,
                                                std::vector<std::string> &warnings)
  {
    using namespace cfm;
    std::vector<RateCheckRecord> records;
    auto                         nodes = model::rate_check_nodes(model);
    if (model.partitioned) // each part's lightest owned node; the lightest of all ranks
      {
        const int           ranks = dynamics::mpi_size();
        std::vector<double> mine, all(2 * nodes.size() * std::size_t(ranks));
        for (const auto &n : nodes)
          mine.insert(mine.end(), {n.mass_per_area, n.stiffness_per_area});
        MPI_Allgather(mine.data(), int(mine.size()), MPI_DOUBLE, all.data(), int(mine.size()),
                      MPI_DOUBLE, dynamics::solver_communicator());
        for (std::size_t l = 0; l < nodes.size(); ++l)
          {
            nodes[l] = {0, 0};
            for (int r = 0; r < ranks; ++r)
              {
                const double *n = &all[mine.size() * std::size_t(r) + 2 * l];
                if (n[0] > 0 && (nodes[l].mass_per_area == 0 || n[0] < nodes[l].mass_per_area))
                  nodes[l] = {n[0], n[1]};
              }
          }
      }
    // Materials with the same law (the same tractions along a probe path) share one
    // check, at the lightest node of them all: an all-breakable scene has three alike.
    auto fingerprint = [&](const laws::Law &law) {
      std::vector<double> f = {law.rate_time()};
      laws::PointHistory  h  = law.initial(false);
      const auto          c  = law.properties();
      const double        d0 =
        std::max(c.ultimate_opening, 2 * law.fracture_energy() / c.tensile_strength) / 50;
      for (int i = 1; i <= 60 && !h.broken; ++i)
        f.push_back(law.evaluate(d0 * i * (1 + 0.1 * (i % 3)), 0.3 * d0 * i, 1e-8, h).normal);
      return law.name() + std::string(reinterpret_cast<const char *>(f.data()), f.size() * sizeof(double));
    };
    std::map<std::string, laws::RateStepCheck> done; // by fingerprint
    std::vector<std::string> keys(model.laws.size());
    std::map<std::string, laws::RateCheckNode> lightest;
    for (std::size_t l = 0; l < model.laws.size(); ++l)
      if (model.laws[l]->rate_dependent() && nodes[l].mass_per_area > 0)
        {
          keys[l]  = fingerprint(*model.laws[l]);
          auto &n  = lightest.emplace(keys[l], nodes[l]).first->second;
          if (nodes[l].mass_per_area < n.mass_per_area)
            n = nodes[l];
        }
    for (std::size_t l = 0; l < model.laws.size(); ++l)
      if (!keys[l].empty())
        nodes[l] = lightest.at(keys[l]);
    for (std::size_t l = 0; l < model.laws.size(); ++l)
      {
        const auto &law = model.laws[l];
        if (!law->rate_dependent() || !(nodes[l].mass_per_area > 0))
          continue;
        RateCheckRecord r;
        r.interface = l < model.law_names.size() ? model.law_names[l] : std::to_string(l);
        r.law       = law->name();
        r.automatic = law->rate_time() < 0;
        r.dt        = dt;
        const std::string where =
          "'" + prm_file + "', subsection 'Interface " + r.interface + "' (Law = " + r.law + ")";
        laws::RateStepCheck check;
        const auto          started = Clock::now();
        const std::string  &key     = keys[l];
        if (const auto same = done.find(key); same != done.end())
          {
            check         = same->second;
            model.laws[l] = law->with_rate_time(check.rate_time);
          }
        else if (r.automatic)
          {
            std::vector<laws::RateStepCheck> tried;
            auto chosen = laws::choose_rate_time(*law, nodes[l], dt, &tried);
            if (chosen)
              model.laws[l] = chosen, check = tried.back();
            else
              {
                // None passes: the largest tried, which smooths the chatter most.
                model.laws[l] = law->with_rate_time(tried.back().rate_time);
                check         = tried.back();
              }
          }
        else
          check = laws::check_rate_step(*law, nodes[l], dt);
        done.emplace(key, check);
        r.seconds   = std::chrono::duration<double>(Clock::now() - started).count();
        r.rate_time = check.rate_time;
        r.passed    = check.passed;
        r.worst     = check.worst().difference;
        char buf[512];
        std::snprintf(buf, sizeof buf,
                      "Interface %s (%s): opening rate relaxation time %s%.3g s = %.3g steps; "
                      "the step %s the law: %s (checked in %.1f s)",
                      r.interface.c_str(), r.law.c_str(), r.automatic ? "(auto) " : "",
                      r.rate_time, r.rate_time / dt, r.passed ? "integrates" : "does NOT integrate",
                      check.describe().c_str(), r.seconds);
        r.text = buf;
        if (!r.passed)
          warnings.push_back(
            where + ": at this time step (" + std::to_string(dt) + " s) " + check.describe() +
            ": the rate acts as a dashpot the explicit step cannot integrate, and the run's "
            "tractions, strengths and crack speeds depend on the step. " +
            (r.automatic ? "No 'Opening rate relaxation time' up to 1024 steps passes; " :
                           "Set 'Opening rate relaxation time [s] = auto' (or a larger time), or ") +
            "lower 'Simulation/Safety factor' until this check passes (doc/model-notes.md "
            "\"Which opening rate\").");
        records.push_back(std::move(r));
      }
    return records;
  }

  /// Where `--restart GIVEN` continues from: GIVEN/checkpoint.h5 (GIVEN an output
  /// directory) or GIVEN itself (a checkpoint file), and the directory the run
  /// goes on writing in, the checkpoint's.
  struct RestartSource
  {
    std::string file, directory;
  };

  RestartSource locate_checkpoint(const std::string &given, const std::string &output_override)
  {
    namespace fs = std::filesystem;
    const fs::path p(given);
    const bool     directory = fs::is_directory(p);
    RestartSource  r;
    if (directory)
      r = {(p / "checkpoint.h5").string(), p.string()};
    else
      r = {p.string(), p.has_parent_path() ? p.parent_path().string() : std::string(".")};
    if (!fs::is_regular_file(r.file))
      throw cfm::io::InputError(
        "--restart '" + given + "': " +
        (directory ? "there is no checkpoint '" + r.file + "'" : std::string("no such checkpoint file")) +
        " (a run writes checkpoint.h5 into its output directory when 'Output/Checkpoint "
        "interval [s]' > 0, and when it is interrupted)");
    std::error_code error;
    if (!output_override.empty() &&
        fs::weakly_canonical(output_override, error) != fs::weakly_canonical(r.directory, error))
      throw cfm::io::InputError("--restart continues in the directory of its checkpoint ('" +
                                r.directory + "'); --output '" + output_override +
                                "' names another: leave --output out (or copy the directory and "
                                "restart from the copy)");
    return r;
  }

  /// A fingerprint of the model a checkpoint belongs to: per cell its mesh
  /// triangle, region and corners' reference positions, summed over the cells in
  /// any order (a part sums its owned cells, over the ranks), so that it is the
  /// same on any rank count and a restart on an edited mesh of the same size is
  /// refused rather than run on another geometry.
  std::uint64_t model_digest(const cfm::model::Model &m)
  {
    std::uint64_t digest = 0;
    for (std::size_t c = 0; c < m.owned_cells; ++c)
      {
        std::uint64_t h   = 1469598103934665603ull;
        auto          mix = [&](const void *data, const std::size_t bytes) {
          const auto *b = static_cast<const unsigned char *>(data);
          for (std::size_t i = 0; i < bytes; ++i)
            h = (h ^ b[i]) * 1099511628211ull;
        };
        mix(&m.cell_mesh_index[c], sizeof m.cell_mesh_index[c]);
        mix(&m.cell_region[c], sizeof m.cell_region[c]);
        for (int j = 0; j < 3; ++j)
          mix(&m.reference_position[2 * m.cell_nodes[3 * c + j]], 2 * sizeof(double));
        digest += h;
      }
    if (m.partitioned && cfm::dynamics::mpi_size() > 1)
      MPI_Allreduce(MPI_IN_PLACE, &digest, 1, MPI_UINT64_T, MPI_SUM, cfm::dynamics::solver_communicator());
    return digest;
  }

  /// The edge directions where cracks can run: inside breakable regions whose own
  /// interface can break (a joint or a region boundary is straight by design, and
  /// elastic regions have no interfaces inside); none if there is no such region.
  std::optional<cfm::mesh::OrientationStatistics> breakable_orientation(const cfm::mesh::Mesh &mesh,
                                                                        const cfm::model::ModelSpec &spec)
  {
    std::vector<int> tags;
    for (const auto &r : spec.regions)
      if (r.type == cfm::model::RegionType::breakable)
        for (const auto &i : spec.interface_materials)
          if (i.region_a == r.name && i.region_b == r.name && i.law->can_break())
            if (const auto it = mesh.surface_tags.find(r.name); it != mesh.surface_tags.end())
              tags.push_back(it->second);
    if (tags.empty())
      return std::nullopt;
    return cfm::mesh::orientation_statistics(mesh, tags);
  }

  int run(const std::string &prm_file, const std::string &output_override, bool quiet,
          const bool strict, const std::vector<std::string> &set_arguments,
          const std::string &restart_from)
  {
    using namespace cfm;
    const int  rank  = dynamics::mpi_rank();
    const int  ranks = dynamics::mpi_size();
    const bool root  = rank == 0;
    quiet            = quiet || !root; // one voice: rank 0 prints and writes
    // Whether some rank failed (collective); `failure` becomes the message of the
    // lowest rank that did.
    auto first_failure = [](std::string &failure) {
      return dynamics::first_failure(failure, MPI_COMM_WORLD);
    };
    install_interrupt_handler(); // a signal during the setup stops before anything is written
    io::Scene                                 scene;
    mesh::MeshStatistics                      mesh_stats;  // of the whole mesh
    std::optional<mesh::OrientationStatistics> orientation; // in the breakable regions
    std::unique_ptr<model::Model>             model;
    std::unique_ptr<dynamics::ExplicitSolver> solver;
    std::unique_ptr<io::ProbeRecorder>        probes;
    std::vector<std::string>                  tool_names; // (scene.solver is moved into the solver)
    double                                    end_time = 0, local_damping = 0;
    bool                                      staged = false;
    std::vector<std::string>                  warnings;
    std::vector<std::string>                  warnings_early; // the rate checks'
    std::vector<RateCheckRecord>              rate_checks;
    std::vector<io::WatchedExpression>        expressions;
    std::optional<dynamics::InitialState>     initial; // a pre-stressed start
    std::vector<std::unique_ptr<monitors::Monitor>> run_monitors;
    std::vector<std::string>                  series_columns;
    std::optional<RestartSource>              restart; // --restart: the checkpoint
    std::optional<io::StateArchive>           restart_state;
    // Everything is read and checked before anything is written.
    try
      {
        std::vector<io::Setting> settings;
        for (const auto &a : set_arguments)
          settings.push_back(io::parse_setting(a));
        if (!restart_from.empty())
          restart = locate_checkpoint(restart_from, output_override);
        scene = io::read_scene(prm_file, restart && output_override.empty() ? restart->directory :
                                                                              output_override,
                               settings);
        if (scene.mpi_model == "auto") // the whole model on one rank, each its part on several
          scene.per_rank_model = ranks > 1;
        // Rank 0 writes: it checks that it can, before anything is written.
        {
          std::string failure;
          if (root)
            try
              {
                io::check_output_directory(scene.output.directory,
                                           "'" + prm_file + "', " +
                                             (output_override.empty() ?
                                                "subsection 'Output', entry 'Directory'" :
                                                "--output"));
              }
            catch (const io::InputError &e)
              {
                failure = e.what();
              }
          int failed = failure.empty() ? 0 : 1;
          MPI_Bcast(&failed, 1, MPI_INT, 0, MPI_COMM_WORLD);
          if (failed)
            throw io::InputError(failure);
        }
        const auto cache =
          (std::filesystem::path(scene.output.directory).parent_path() / ".mesh-cache").string();
        // Rank 0 meshes a .geo first; the others then find it in the cache. A
        // failure on rank 0 is shared, so that no rank waits for it forever.
        std::string mesh_file, failure;
        if (root && scene.particle_spacing == 0)
          try
            {
              mesh_file = resolve_mesh(scene.mesh_file, cache, scene.geometry_parameters);
            }
          catch (const std::exception &e)
            {
              failure = e.what();
            }
        int failed = failure.empty() ? 0 : 1;
        MPI_Bcast(&failed, 1, MPI_INT, 0, MPI_COMM_WORLD);
        if (failed)
          throw mesh::MeshError(root ? failure : "meshing failed on rank 0");
        // The mesh, on rank 0 (read through the Gmsh API, or packed particles). The
        // whole and the replicated model take it whole on every rank; a per-rank
        // model gives each rank its piece (mesh::distribute_mesh), so that no other
        // rank ever holds the whole mesh. What needs the whole mesh (the tools'
        // curves, its statistics) is done where it is and said to every rank.
        const bool     whole_everywhere = !scene.per_rank_model;
        const bool     holds_whole      = root || whole_everywhere;
        const MPI_Comm world            = MPI_COMM_WORLD;
        mesh::Mesh     mesh;
        if (scene.particle_spacing == 0)
          mesh = whole_everywhere ? mesh::read_gmsh_on_root(mesh_file, scene.length_unit, &world) :
                                    mesh::read_gmsh_root_only(mesh_file, scene.length_unit, &world);
        failure.clear();
        if (holds_whole)
          try
            {
              if (scene.particle_spacing > 0) // deterministic: each rank that needs it makes the same
                mesh = mesh::generate_particles(scene.mesh_file, {scene.particle_spacing,
                                                                  scene.mesh_seed, scene.length_unit});
              for (auto &tool : scene.solver.tools)
                if (!tool.curve.empty())
                  tool.vertices = take_tool_curve(mesh, tool.name, tool.curve, tool.closed, prm_file);
              mesh_stats  = mesh::statistics(mesh);
              orientation = breakable_orientation(mesh, scene.model);
            }
          catch (const io::InputError &e)
            {
              failure = std::string("I") + e.what(); // (an input error: said as it is)
            }
          catch (const std::exception &e)
            {
              failure = std::string("M") + e.what();
            }
        if (first_failure(failure))
          {
            if (failure[0] == 'I')
              throw io::InputError(failure.substr(1));
            throw mesh::MeshError(failure.substr(1));
          }
        if (!whole_everywhere && ranks > 1)
          {
            for (auto &tool : scene.solver.tools)
              if (!tool.curve.empty())
                dynamics::broadcast_records(tool.vertices);
            std::vector<mesh::MeshStatistics> s(1, mesh_stats);
            dynamics::broadcast_records(s);
            mesh_stats = s[0];
            std::vector<mesh::OrientationStatistics> o;
            if (orientation)
              o.push_back(*orientation);
            dynamics::broadcast_records(o);
            orientation.reset();
            if (!o.empty())
              orientation = o[0];
          }
        if (scene.per_rank_model) // METIS through deal.II's fully distributed triangulation
          model = std::make_unique<model::Model>(
            model::build_part(root ? &mesh : nullptr, scene.model, MPI_COMM_WORLD));
        else
          model = std::make_unique<model::Model>(model::build_model(mesh, scene.model));
        mesh = mesh::Mesh(); // (the run holds its model alone)
        end_time      = scene.solver.end_time;
        local_damping = scene.solver.local_damping;
        staged        = scene.solver.staged.stage_duration > 0;
        for (const auto &t : scene.solver.tools)
          tool_names.push_back(t.name);
        io::check_expressions(*model, scene.solver, scene.length_unit);
        if (scene.initial_state != "rest")
          {
            if (!quiet)
              std::printf("initial state: %s ...\n", scene.initial_state.c_str());
            dynamics::StaticOptions options;
            const bool              on_ranks = model->partitioned && ranks > 1;
            if (scene.static_solver == "cholmod" && on_ranks)
              throw io::InputError("'" + prm_file + "', subsection 'Initial state', entry "
                                   "'Linear solver': cholmod runs in one process; a per-rank "
                                   "model on " + std::to_string(ranks) + " ranks (the default "
                                   "'Simulation/MPI model' on several ranks) solves with "
                                   "amesos-mumps, amesos-klu or cg-ml (or auto)");
            options.method = scene.static_solver == "auto" ? (on_ranks ? "amesos-mumps" : "cholmod") :
                                                             scene.static_solver;
            try
              {
                initial = scene.initial_state == "static" ?
                            dynamics::static_initial_state(*model, scene.solver, options) :
                            dynamics::relaxed_initial_state(*model, scene.solver, scene.relaxation);
              }
            catch (const std::exception &e)
              {
                throw io::InputError("'" + prm_file + "', subsection 'Initial state', entry "
                                     "'Type': " + e.what());
              }
            scene.solver.initial_displacement = initial->displacement;
            if (!quiet)
              std::printf("initial state: %s in %.2f s%s: stored %.4e J (bulk %.4e, "
                          "interfaces %.4e), residual %.2e, kinetic energy dropped %.2e J\n",
                          initial->method.c_str(), initial->seconds,
                          initial->steps ? (" (" + std::to_string(initial->steps) + " steps)").c_str() :
                          initial->linear_solver.empty() ? "" :
                          (" (" + initial->linear_solver +
                           (initial->iterations ? ", " + std::to_string(initial->iterations) + " iterations" : std::string()) +
                           ")").c_str(),
                          initial->bulk_energy + initial->interface_energy, initial->bulk_energy,
                          initial->interface_energy, initial->residual, initial->residual_kinetic);
            if (!initial->note.empty() && !quiet)
              std::printf("initial state: %s\n", initial->note.c_str());
            if (!initial->converged)
              warnings.push_back("the damped relaxation of the initial state stopped after " +
                                 std::to_string(initial->steps) +
                                 " steps at an unbalanced-force ratio of " +
                                 std::to_string(initial->residual) + " (tolerance " +
                                 std::to_string(scene.relaxation.tolerance) + ")");
          }
        expressions = io::watched_expressions(scene.solver); // valid after the move
        try
          {
            // Rate laws are checked at the run's step, and `auto` response times
            // chosen, before the solver compiles the laws (rate_time_checks).
            const bool rate_laws =
              std::any_of(model->laws.begin(), model->laws.end(),
                          [](const auto &l) { return l->rate_dependent(); });
            if (rate_laws)
              {
                const double dt = dynamics::ExplicitSolver(*model, scene.solver).time_step();
                rate_checks     = rate_time_checks(*model, dt, prm_file, warnings_early);
              }
            solver = std::make_unique<dynamics::ExplicitSolver>(*model, std::move(scene.solver));
          }
        catch (const dynamics::TimeStepAboveBound &e)
          {
            // The solver's own words; the step it refuses is this entry's.
            throw io::InputError("'" + prm_file +
                                 "', subsection 'Simulation', entry 'Time step [s]': " + e.what());
          }
        if (!scene.probes.empty())
          probes = std::make_unique<io::ProbeRecorder>(*model, scene.probes, root);
        for (const auto &request : scene.monitors)
          {
            const monitors::Setup setup{*model, tool_names, scene.model.thickness, request.values,
                                        prm_file};
            run_monitors.push_back(monitors::find_monitor(request.name)->create(setup));
            for (auto &c : run_monitors.back()->columns())
              series_columns.push_back(std::move(c));
          }
        warnings.insert(warnings.begin(), scene.warnings.begin(), scene.warnings.end());
        warnings.insert(warnings.end(), warnings_early.begin(), warnings_early.end());
        for (auto &w : io::plausibility_warnings(
               {scene, *model, end_time, solver->time_step(), series_columns.size()}))
          warnings.push_back(std::move(w));
      }
    catch (const io::InputError &e)
      {
        if (root)
          std::cerr << "cfm: error: " << e.what() << '\n';
        return 2;
      }
    catch (const std::exception &e) // mesh, model and solver errors
      {
        if (root)
          std::cerr << "cfm: error: '" << prm_file << "': " << e.what() << '\n';
        return 2;
      }

    {
      int signalled = interrupt_signal != 0 ? 1 : 0;
      MPI_Allreduce(MPI_IN_PLACE, &signalled, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
      if (signalled)
        {
          if (root)
            std::cerr << "cfm: interrupted during the setup: nothing written\n";
          return 130;
        }
    }
    // The cohesive zone against the mesh: Hillerborg's l_ch = E' G_f / t_c^2 and
    // the Dugdale-Barenblatt length pi/8 l_ch of a static crack (Anderson 1995, the
    // thesis's reference), in mean edges; fewer than 3 leave the law's softening to
    // one or two points, and the crack's speed and path to the mesh.
    std::vector<std::string> cohesive_zones;
    {
      const auto edges = mesh_stats.edge_mean;
      for (const auto &i : scene.model.interface_materials)
        {
          if (!i.law->can_break() || !(i.law->fracture_energy() > 0))
            continue;
          const model::RegionSpec *region = nullptr;
          for (const auto &r : scene.model.regions)
            if (r.name == i.region_a)
              region = &r;
          if (!region)
            continue;
          const double E  = region->material.youngs_modulus, nu = region->material.poissons_ratio;
          const double Ep = scene.model.plane_strain ? E / (1 - nu * nu) : E;
          const double tc = i.law->properties().tensile_strength;
          const double l_ch = Ep * i.law->fracture_energy() / (tc * tc);
          const double dugdale = 3.14159265358979 / 8 * l_ch;
          char line[320];
          std::snprintf(line, sizeof line,
                        "Interface %s-%s: cohesive zone E'G_f/t_c^2 = %.3g mm, pi/8 of it (Dugdale) "
                        "%.3g mm = %.2g mean edges of %.3g mm",
                        i.region_a.c_str(), i.region_b.c_str(), l_ch * 1e3, dugdale * 1e3,
                        dugdale / edges, edges * 1e3);
          cohesive_zones.push_back(line);
          // Warned in dynamic runs, where the crack's speed and path are what is
          // measured; a quasi-static laboratory model calibrated on its own particles
          // (thesis chapters 6, 7) only gets the line above.
          if (dugdale < 3 * edges && !scene.quasi_static)
            warnings.push_back("'" + prm_file + "', subsection 'Interface " + i.region_a + "-" +
                               i.region_b + "': the cohesive zone spans fewer than 3 edges (" +
                               std::string(line + std::string(line).find("pi/8")) +
                               "): its softening rests on one or two points and the crack's "
                               "speed and path on the mesh (rate parameters fitted on this "
                               "mesh absorb it, thesis Eq 8-10); refine to h < " +
                               std::to_string(dugdale / 3 * 1e3) + " mm");
        }
    }
    std::string orientation_text; // (breakable_orientation)
    if (orientation)
      {
        orientation_text = "edge directions inside breakable regions: " + orientation_line(*orientation);
        if (orientation->anisotropic())
          warnings.push_back("'" + prm_file + "', subsection 'Mesh': " + orientation_warning(*orientation));
      }
    if (root)
      for (const auto &w : warnings)
        std::cerr << "cfm: warning: " << w << '\n';
    if (strict && !warnings.empty())
      {
        if (root)
          std::cerr << "cfm: error: '" << prm_file << "': " << warnings.size() << " warning"
                    << (warnings.size() > 1 ? "s" : "") << " and --strict: nothing written\n";
        return 2;
      }

    // A step of a restart (reading, comparing, loading; collective): a failure on
    // any rank refuses the restart on all, with the lowest failing rank's message.
    auto restart_refused = [&](auto &&step) {
      std::string failure;
      try
        {
          step();
        }
      catch (const io::InputError &e)
        {
          failure = e.what();
        }
      catch (const std::exception &e)
        {
          failure = "--restart '" + restart->file + "': " + e.what();
        }
      if (!first_failure(failure))
        return false;
      if (root)
        std::cerr << "cfm: error: " << failure << '\n';
      return true;
    };
    // --restart: the checkpoint, and the scene it was written by against this
    // one, before anything is written.
    if (restart && restart_refused([&] {
          // The scene that wrote it first (rank 0's copy), then the state: on
          // another rank count mapped onto these ranks by the entities' keys.
          const auto written = io::read_checkpoint_header(restart->file, dynamics::solver_communicator());
          const auto differences = io::parameter_differences(
            written.used_parameters, scene.used_parameters,
            {"Simulation/End time [s]", "Output/Checkpoint interval [s]", "Output/Directory"});
          if (!differences.empty())
            {
              std::string text = "'" + prm_file + "' (with its --set) is not the scene that wrote the "
                                 "checkpoint '" + restart->file + "': ";
              for (std::size_t i = 0; i < differences.size(); ++i)
                text += (i ? "; " : "") + differences[i];
              throw io::InputError(text + ". A restart continues the same scene; it may change "
                                          "'Simulation/End time [s]' and 'Output/Checkpoint interval [s]'");
            }
          // What another rank count cannot carry: the replicated model on several
          // ranks (whole-model arrays of which each rank advances its share, not
          // keyed by entity).
          if (written.ranks != ranks && scene.mpi_model == "replicated" && std::max(written.ranks, ranks) > 1)
            throw io::InputError("--restart '" + restart->file + "': it was written on " +
                                 std::to_string(written.ranks) + " rank" + (written.ranks == 1 ? "" : "s") +
                                 " and this run has " + std::to_string(ranks) +
                                 ": with 'Simulation/MPI model = replicated' a checkpoint restarts on as "
                                 "many ranks (with 'auto' or 'per rank' on any rank count)");
          const auto indices = dynamics::checkpoint_indices(*model);
          restart_state.emplace(io::read_checkpoint(restart->file, dynamics::solver_communicator(),
                                                    written.ranks != ranks ? &indices : nullptr));
        }))
      return 2;

    const std::string dir = scene.output.directory;
    {
      int failed = 0;
      if (root)
        try
          {
            std::filesystem::create_directories(dir);
            // A restart keeps the frames up to its checkpoint (FieldWriter::checkpoint
            // removes the later ones and rewrites the records).
            if (!restart)
              {
                std::filesystem::remove_all(dir + "/fields");
                // An earlier run's series records would name frames no longer there.
                for (const char *series : {"bulk", "interfaces", "tools"})
                  for (const char *record : {".pvd", ".xdmf"})
                    std::filesystem::remove(dir + "/" + series + record);
                std::filesystem::remove(dir + "/checkpoint.h5");
              }
            std::ofstream(dir + "/used.prm") << scene.used_parameters;
          }
        catch (const std::filesystem::filesystem_error &e)
          {
            std::cerr << "cfm: error: cannot write the output directory '" << dir
                      << "': " << e.code().message() << '\n';
            failed = 1;
          }
      MPI_Bcast(&failed, 1, MPI_INT, 0, MPI_COMM_WORLD);
      if (failed)
        return 2;
    }
    const auto &stats = mesh_stats;
    std::ostream &log = std::cout;
    if (!quiet)
      {
        log << "cfm: " << prm_file << (scene.title.empty() ? "" : " — " + scene.title)
            << (ranks > 1 ? " (" + std::to_string(ranks) + " ranks)" : "") << '\n';
        print_statistics(stats, model->total_points, scene.length_unit, log);
        for (const auto &line : cohesive_zones)
          log << line << '\n';
        for (const auto &r : rate_checks)
          log << r.text << '\n';
        if (!orientation_text.empty())
          log << orientation_text << '\n';
        char buf[256];
        std::snprintf(buf, sizeof buf,
                      "time step %.4g s (%.2g x the stable bound %s s), %.0f %ssteps%s\n",
                      solver->time_step(), solver->time_step() / solver->stable_time_step(),
                      dynamics::number_at_most(solver->stable_time_step()).c_str(),
                      std::ceil(end_time / solver->time_step()), staged ? "loading " : "",
                      staged ? " and the relaxations" : "");
        log << buf;
        if (scene.model.mass_scaling > 1)
          log << "mass scaling " << scene.model.mass_scaling << ": inertia as at "
              << std::sqrt(scene.model.mass_scaling) << " x the loading speed\n";
      }
    const double dt       = solver->time_step();
    const auto   n_steps  = std::size_t(std::ceil(end_time / dt - 1e-9));

    std::unique_ptr<io::TimeSeriesWriter> series;
    std::unique_ptr<io::FieldWriter>      fields;
    if (root && !restart) // (a restart continues the file: checkpoint_run)
      series = std::make_unique<io::TimeSeriesWriter>(dir + "/time_series.csv", series_columns);
    std::vector<double> row;
    row.reserve(series_columns.size());
    if (scene.output.write_fields) // every rank: it writes its part, or takes part in HDF5's calls
      fields = std::make_unique<io::FieldWriter>(dir, *model, scene.output.fields,
                                                 scene.output.field_format,
                                                 dynamics::solver_communicator());
    if (probes && !restart)
      probes->start(*solver, dir);

    const bool   terminal = progress_redraws() && !quiet;
    const auto   start    = Clock::now();
    auto         last_progress = start;
    double       next_series = 0, next_field = 0;
    bool         unstable = false;
    dynamics::EnergyMonitor monitor;
    // The one known constitutive cause of created energy, named only where it applies.
    std::string stop_hint;
    for (const auto &law : model->laws)
      if (local_damping == 0 && stop_hint.empty() && !law->energy_caveat().empty())
        stop_hint = law->energy_caveat() + " ";
    dynamics::Measurements last;
    bool        watch_fragments = !scene.quasi_static && !solver->contact_statistics() &&
                           model->total_points > 0;
    std::size_t broken_seen = std::size_t(-1), bodies_at_start = 0;

    // Interrupts and expressions that turned NaN, agreed across ranks so that all
    // stop at the same step: every step on one rank, else every ~1e6 cell-steps
    // (one small allreduce) and at every measurement.
    const std::size_t check_every =
      ranks == 1 ? 1 : std::clamp<std::size_t>((std::size_t(1) << 20) / std::max<std::size_t>(model->total_cells, 1), 1, 1024);
    bool        interrupted = false, bad_expression = false, last_step = false, output_failed = false;
    std::string stop_message;
    std::string finished_by; // a monitor's reason to end the run early (completed)
    // Returns true if an expression gave a non-finite value on some rank (and sets
    // stop_message); sets `interrupted` if some rank caught a signal.
    auto agree = [&](const double t) {
      int flags[2] = {interrupt_signal != 0 ? 1 : 0, 0};
      for (std::size_t i = 0; i < expressions.size() && !flags[1]; ++i)
        if (expressions[i].status->seen)
          flags[1] = int(expressions.size() - i); // the first in settings order wins
      if (ranks > 1)
        MPI_Allreduce(MPI_IN_PLACE, flags, 2, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
      interrupted = interrupted || flags[0];
      if (!flags[1])
        return false;
      const auto &e = expressions[expressions.size() - flags[1]];
      // Where and when: from the rank that saw it first.
      struct
      {
        double t;
        int    rank;
      } first = {e.status->seen ? e.status->t : 1e300, rank};
      double where[3] = {e.status->x, e.status->y, e.status->value};
      if (ranks > 1)
        {
          MPI_Allreduce(MPI_IN_PLACE, &first, 1, MPI_DOUBLE_INT, MPI_MINLOC, MPI_COMM_WORLD);
          MPI_Bcast(where, 3, MPI_DOUBLE, first.rank, MPI_COMM_WORLD);
        }
      std::ostringstream m;
      m << e.entry << ": '" << e.text << "' became " << (std::isnan(where[2]) ? "NaN" : "infinite")
        << " at t = " << first.t << " s";
      if (!e.uniform)
        m << " (x = " << where[0] << " m, y = " << where[1] << " m)";
      m << "; the run stopped at t = " << t << " s with the output so far in " << dir;
      stop_message = m.str();
      return true;
    };
    // The guard of a quasi-static run: kinetic energy and (continuous loading only)
    // damping work over the external work while the bodies are being loaded.
    dynamics::QuasiStaticGuard quasi_static_guard(scene.kinetic_energy_limit,
                                                  staged ? 0.0 : scene.damping_work_limit);

    // Checkpoints (issue 11, item 5): everything the loop carries from step to
    // step, in one list that both saves and loads (io/state_archive.h): the
    // solver (fields, interface and contact history, tools, energy accounts), the
    // monitors, the energy monitor and the guard, the probes and the writers'
    // places in their files, the loop's clocks and its warnings.
    const std::string checkpoint_path = dir + "/checkpoint.h5";
    const std::size_t warnings_before_loop = warnings.size();
    double            next_checkpoint      = scene.output.checkpoint_interval;
    double            wall_before          = 0; // the earlier runs' (a restart)
    std::size_t       first_n = 0, steps_at_start = 0, checkpoints_written = 0;
    double            checkpoint_seconds = 0, checkpoint_bytes = 0;
    // The last checkpoint on disk (its step and time; none: step -1).
    std::size_t       checkpoint_step = std::size_t(-1);
    double            checkpoint_time = 0;
    auto checkpoint_run = [&](io::StateArchive &a, std::size_t &n) {
      a.enter("run");
      std::string parameters = scene.used_parameters; // compared before loading
      a.text("used_parameters", parameters);
      const std::uint64_t digest = model_digest(*model);
      std::uint64_t       saved  = digest;
      a.value("model_digest", saved);
      if (saved != digest)
        throw std::runtime_error("its model differs from this scene's (the same entries, but "
                                 "another mesh: was the mesh file changed? or was it written by "
                                 "another version of cfm?)");
      a.value("loop_step", n);
      a.value("next_series", next_series);
      a.value("next_field", next_field);
      a.value("next_checkpoint", next_checkpoint);
      double wall = wall_before + std::chrono::duration<double>(Clock::now() - start).count();
      a.value("wall_time", wall, io::StateArchive::root());
      a.value("watch_fragments", watch_fragments);
      a.value("broken_seen", broken_seen);
      a.value("bodies_at_start", bodies_at_start);
      std::string run_warnings; // the warnings of the run so far, one per line
      for (std::size_t i = warnings_before_loop; i < warnings.size(); ++i)
        run_warnings += warnings[i] + '\n';
      a.text("warnings", run_warnings, io::StateArchive::root());
      std::uint64_t series_bytes = series ? series->bytes() : 0; // (rank 0 writes it)
      a.value("time_series_bytes", series_bytes, io::StateArchive::root());
      a.leave();
      if (!a.saving())
        {
          wall_before = wall;
          warnings.resize(warnings_before_loop);
          std::istringstream in(run_warnings);
          for (std::string w; std::getline(in, w);)
            warnings.push_back(w);
        }
      // The state first, the files last: a checkpoint of another model is refused
      // before any file is cut back to it.
      solver->checkpoint(a);
      monitor.checkpoint(a);
      quasi_static_guard.checkpoint(a);
      for (std::size_t i = 0; i < run_monitors.size(); ++i)
        {
          a.enter("monitor/" + scene.monitors[i].name);
          run_monitors[i]->checkpoint(a);
          a.leave();
        }
      if (probes)
        probes->checkpoint(a, dir);
      if (fields)
        fields->checkpoint(a);
      if (!a.saving() && root)
        series = std::make_unique<io::TimeSeriesWriter>(dir + "/time_series.csv", series_bytes);
    };
    if (restart_state)
      {
        if (restart_refused([&] { checkpoint_run(*restart_state, first_n); }))
          return 2;
        ++first_n;             // the checkpoint was taken at the end of that pass
        restart_state.reset(); // (its copy of the state)
        last            = solver->measurements();
        steps_at_start  = solver->steps_done();
        checkpoint_step = steps_at_start, checkpoint_time = solver->time();
        if (!quiet)
          log << "restart: from " << restart->file << " at step " << steps_at_start
              << " (t = " << solver->time() << " s)\n";
      }
    const double fraction_at_start = double(solver->loading_steps_done()) / double(n_steps + 1);

    // n_steps steps of the loading clock (all steps unless loading is staged, when
    // the relaxations come on top).
    for (std::size_t n = first_n;; ++n)
      {
        const double t       = n * dt;
        const bool   final_step =
          solver->loading_steps_done() >= n_steps && !solver->relaxing();
        // After an interrupt, one more step measures the state where the run stops.
        const bool   measure = t >= next_series - 0.5 * dt || final_step || last_step;
        solver->step(measure);
        if (probes)
          probes->after_step(*solver);
        if ((n % check_every == 0 || measure) && agree(solver->time()))
          {
            bad_expression = true; // before the measurement blames the solution
            break;
          }
        if (measure)
          {
            last = solver->measurements();
            row.clear();
            for (const auto &mon : run_monitors)
              {
                mon->measure({*model, *solver, last}, row);
                if (finished_by.empty())
                  finished_by = mon->finished();
              }
            if (series)
              series->write(last.step, last.time, row);
            // (A sample off the grid -- where an interrupt, a monitor or the end
            // stops the run -- leaves the grid as it is: a restart from its
            // checkpoint samples where the uninterrupted run does.)
            if (t >= next_series - 0.5 * dt)
              next_series += scene.output.series_interval;
            // Every sample is judged, from the first step (the error is measured
            // against the largest energy so far or the scene's energy floor).
            const auto verdict = monitor.update(last);
            if (verdict == dynamics::EnergyMonitor::Verdict::non_finite)
              {
                unstable = true;
                solver->gather_state(); // collective: every rank takes this branch
                stop_message = monitor.message() + ". Where: " +
                               dynamics::locate_non_finite(*model, *solver).describe();
                if (root)
                  std::cerr << "\ncfm: error: " << stop_message
                            << ". The time series up to here is in " << dir << '\n';
                break;
              }
            if (verdict == dynamics::EnergyMonitor::Verdict::stop)
              {
                // Half the energy unaccounted for: the answer is meaningless. Say
                // where, as measured, and which known causes this scene has.
                unstable = true;
                solver->gather_state(); // collective: every rank takes this branch
                std::string causes =
                  "Measured at the stop: " +
                  dynamics::locate_kinetic_energy(*model, *solver, 5 * stats.edge_mean).describe() +
                  ". ";
                for (const auto &r : rate_checks)
                  if (!r.passed)
                    causes += "Interface " + r.interface + ": the step does not integrate its "
                              "rate law (the check before the run). ";
                if (!stop_hint.empty())
                  causes += "Known for this configuration: " + stop_hint + " ";
                // Central differences crossing the laws' stiffness kinks (open and
                // closed, a broken edge's penalty, contact) create energy at a rate
                // that grows steeply with the step (doc/model-notes.md): the first
                // remedy whatever the measurement says.
                if (solver->safety_factor() > 0.15)
                  {
                    char text[400];
                    std::snprintf(text, sizeof text,
                                  "The step is %.2g of the stable bound: a smaller "
                                  "'Simulation/Safety factor' is the first thing to try (R6's "
                                  "all-breakable strip at N = 4 blew up at 0.4, kept its books "
                                  "to 3e-4 and 9e-4 for 60 us at 0.3 and 0.2). ",
                                  solver->safety_factor());
                    causes += text;
                  }
                stop_message = monitor.message() + ". " + causes;
                if (root)
                  std::cerr << "\ncfm: error: " << monitor.message() << ". " << causes
                            << "Stopped; the time series up to here is in " << dir << '\n';
                break;
              }
            // A cell turned inside out: no force in the model holds it there, and
            // the energy it then holds is meaningless (R6's all-breakable strip at
            // N = 14: a freed triangle at the slit tip, then the energy blow-up;
            // doc/reproduction/R6.md "Branching"). Said where and when, and stopped.
            if (const auto inverted = solver->first_inverted_cell())
              {
                unstable = true;
                char text[700];
                std::snprintf(text, sizeof text,
                              "triangle %zu of the mesh (region '%s', reference centroid (%.6g, %.6g) m) is "
                              "inverted at t = %.4g s (signed area %.3g of its reference): "
                              "nothing in the model holds a cell turned inside out, and the "
                              "energy balance after it is meaningless. Its neighbours' closed "
                              "interface penalties (k_t) or contact pressed a corner through "
                              "the cell; in R6's strip a smaller 'Simulation/Safety factor' did not prevent "
                              "it (doc/reproduction/R6.md, \"Branching\")",
                              inverted->mesh_triangle, model->regions[inverted->region].name.c_str(),
                              inverted->centroid[0], inverted->centroid[1], last.time,
                              inverted->area_ratio);
                stop_message = text;
                if (root)
                  std::cerr << "\ncfm: error: " << text << ". Stopped; the time series up to here is in "
                            << dir << '\n';
                break;
              }
            if (verdict == dynamics::EnergyMonitor::Verdict::warn && root)
              std::cerr << "\ncfm: warning: " << monitor.message() << '\n';
            if (scene.quasi_static)
              quasi_static_guard.update(last);
            // A dynamic run without contact: once a piece breaks free, nothing keeps
            // it out of the others (only a broken edge's own faces push on each
            // other, through its law). Said when the first fragment forms.
            if (watch_fragments && last.broken != broken_seen)
              {
                broken_seen = last.broken;
                const std::size_t bodies = // collective
                  dynamics::bodies_over_ranks(*model, solver->broken_points(), solver->ranks()).count;
                if (bodies_at_start == 0)
                  bodies_at_start = bodies;
                else if (bodies > bodies_at_start)
                  {
                    watch_fragments = false;
                    char text[400];
                    std::snprintf(text, sizeof text,
                                  "at t = %.4g s the bodies broke into %zu pieces (%zu at the "
                                  "start) in a dynamic run without contact: fragments that "
                                  "separate pass through each other and through the outline. "
                                  "Set 'Contact = true' in subsection 'Simulation' if they may "
                                  "meet again",
                                  last.time, bodies, bodies_at_start);
                    warnings.push_back(text);
                    if (root)
                      std::cerr << (terminal ? "\n" : "") << "cfm: warning: " << text << '\n';
                  }
              }
          }
        if (scene.output.write_fields &&
            (t >= next_field - 0.5 * dt || final_step || last_step || !finished_by.empty()))
          {
            solver->gather_state(); // collective
            // A frame that cannot be written (disk full, no permission) stops the
            // run on every rank with the reason; the time series so far is kept.
            std::string failure;
            try
              {
                fields->write(*solver, solver->time());
              }
            catch (const std::exception &e)
              {
                failure = e.what();
              }
            if (first_failure(failure))
              {
                char when[64];
                std::snprintf(when, sizeof when, "%.6g", solver->time());
                stop_message =
                  std::string("writing the field frame at t = ") + when + " s failed: " + failure;
                if (root)
                  std::cerr << "\ncfm: error: " << stop_message << '\n';
                output_failed = true;
                break;
              }
            if (t >= next_field - 0.5 * dt)
              next_field += scene.output.field_interval;
          }
        const auto   now     = Clock::now();
        const double elapsed = std::chrono::duration<double>(now - start).count();
        const double since   = std::chrono::duration<double>(now - last_progress).count();
        if (!quiet && (since > (terminal ? 0.25 : 10.0) || final_step))
          {
            last_progress = now;
            // Staged: the loading clock's share (the relaxations to come are unknown).
            const double frac = double(solver->loading_steps_done()) / double(n_steps + 1);
            char         buf[320];
            char         stage[96] = "";
            if (staged)
              std::snprintf(stage, sizeof stage, "  stage %zu%s  ratio %.1e",
                            solver->staged_statistics().stages,
                            solver->relaxing() ? " relaxing" : "", last.unbalanced_force_ratio);
            // (A restarted run: the rate of its own steps.)
            const double done = frac - fraction_at_start;
            std::snprintf(buf, sizeof buf,
                          "step %zu%s%zu  t = %.4g s  %5.1f%%  ETA %s  energy error %.2e  "
                          "broken %zu/%zu%s",
                          n, staged ? ", loading " : "/", staged ? solver->loading_steps_done() : n_steps,
                          t, 100 * frac,
                          format_duration(done > 0 ? elapsed * (1 - frac) / done : 0).c_str(),
                          last.energy_error, last.broken, model->total_points, stage);
            log << (terminal ? "\r" : "") << buf << (terminal ? "\033[K" : "\n") << std::flush;
          }
        // A checkpoint at the first sample at or after each multiple of the
        // interval, and where the run ends (a later End time or a resubmitted
        // job goes on from there): ended by a monitor (at a sample), or, before
        // the step that measures the end, completed or interrupted. A measured
        // step is not bitwise an unmeasured one (the measured path evaluates
        // every cell in the general code, the other in the vector kernel), so
        // the state saved is one the uninterrupted run also passes through: a
        // sample of its grid or an unmeasured step, never the extra measurement
        // of the end. Only sound states reach here: a stop for NaN, energy or an
        // inverted cell broke out above, and the previous checkpoint stays.
        const bool next_is_final = solver->loading_steps_done() >= n_steps && !solver->relaxing();
        if (scene.output.checkpoint_interval > 0 && !last_step && !final_step &&
            ((measure && solver->time() >= next_checkpoint - 0.5 * dt) || !finished_by.empty() ||
             interrupted || next_is_final))
          {
            while (next_checkpoint <= solver->time() + 0.5 * dt)
              next_checkpoint += scene.output.checkpoint_interval;
            const auto  begun = Clock::now();
            std::string failure;
            try
              {
                io::StateArchive archive(io::StateArchive::Mode::save);
                std::size_t      at = n;
                checkpoint_run(archive, at);
                io::write_checkpoint(checkpoint_path, archive, dynamics::solver_communicator());
              }
            catch (const std::exception &e)
              {
                failure = e.what();
              }
            if (first_failure(failure))
              {
                char when[64];
                std::snprintf(when, sizeof when, "%.6g", solver->time());
                stop_message = std::string("writing the checkpoint at t = ") + when + " s failed: " + failure;
                if (root)
                  std::cerr << "\ncfm: error: " << stop_message << '\n';
                output_failed = true;
                break;
              }
            ++checkpoints_written;
            checkpoint_step = solver->steps_done(), checkpoint_time = solver->time();
            checkpoint_seconds += std::chrono::duration<double>(Clock::now() - begun).count();
            if (root)
              {
                std::error_code error;
                checkpoint_bytes = double(std::filesystem::file_size(checkpoint_path, error));
              }
          }
        if (last_step || final_step)
          break;
        if (!finished_by.empty())
          {
            if (!quiet)
              log << (terminal ? "\n" : "") << "cfm: " << finished_by << ": the run ends at t = "
                  << solver->time() << " s\n";
            break;
          }
        last_step = interrupted;
      }
    if (terminal)
      log << '\n';
    // A run stopped for its state: the last sound state is the checkpoint, if any.
    if ((unstable || bad_expression) && checkpoint_step != std::size_t(-1))
      {
        char text[512];
        std::snprintf(text, sizeof text,
                      "The last good checkpoint is %s (step %zu, t = %.6g s): --restart %s "
                      "continues from it (the same scene; a smaller step needs a fresh run)",
                      checkpoint_path.c_str(), checkpoint_step, checkpoint_time, dir.c_str());
        stop_message += std::string(stop_message.empty() ? "" : ". ") + text;
        if (root)
          std::cerr << "cfm: " << text << '\n';
      }
    if (root && bad_expression)
      std::cerr << "cfm: error: " << stop_message << '\n';
    if (root && interrupted)
      std::cerr << "cfm: interrupted ("
                << (interrupt_signal == SIGTERM ? "SIGTERM" :
                    interrupt_signal == SIGINT  ? "SIGINT" :
                    interrupt_signal == SIGUSR1 ? "SIGUSR1" :
                                                  "a signal to another rank")
                << ") after step " << solver->steps_done() << " of " << n_steps << " (t = "
                << solver->time() << " s); the output up to here is in " << dir
                << (checkpoint_step != std::size_t(-1) ?
                      "; checkpoint.h5 holds step " + std::to_string(checkpoint_step) +
                        ": --restart " + dir + " continues from it" :
                      std::string())
                << '\n';
    // A stop before the first sample was copied (an expression that turned NaN in
    // the first step): the solver's own record, sized for every boundary and tool.
    if (last.boundary_force.size() != model->boundaries.size())
      last = solver->measurements();
    const int exit_code = bad_expression ? 2 : unstable ? 3 : output_failed ? 4 : interrupted ? 130 : 0;
    const double wall = std::chrono::duration<double>(Clock::now() - start).count();
    solver->gather_state(); // collective
    // A stop before the first sample: the monitors see the solver's own record.
    if (row.empty() && !run_monitors.empty())
      for (const auto &mon : run_monitors)
        mon->measure({*model, *solver, last}, row); // collective
    for (const auto &mon : run_monitors)
      mon->gather({*model, *solver, last}); // collective
    io::CrackPicture crack_picture;
    const bool       draw_cracks = model->total_points > 0;
    if (draw_cracks)
      crack_picture = io::gather_crack_picture(*model, *solver); // collective
    // All ranks leave together: mpirun ends the job once one rank exits non-zero,
    // which must not cut rank 0 off while it writes.
    if (!root)
      {
        MPI_Barrier(MPI_COMM_WORLD);
        return exit_code;
      }
    if (draw_cracks)
      io::write_crack_picture(dir + "/crack.png", crack_picture);

    monitors::SummaryEntries measured;
    for (const auto &mon : run_monitors)
      {
        mon->summarize(measured);
        mon->plot(dir);
      }
    io::JsonObject mesh_json;
    mesh_json.add("cells", (long long)stats.cells)
      .add("vertices", (long long)stats.vertices)
      .add("edge_min_m", stats.edge_min)
      .add("edge_mean_m", stats.edge_mean)
      .add("edge_max_m", stats.edge_max)
      .add("smallest_angle_deg", stats.smallest_angle_deg);
    io::JsonObject summary;
    summary.add("scene", prm_file)
      .add("status", std::string(bad_expression ? "bad_input" :
                                 unstable       ? "unstable" :
                                 output_failed  ? "output_failed" :
                                 interrupted    ? "interrupted" :
                                                  "completed"))
      .add("steps", (long long)solver->steps_done())
      .add("simulated_time_s", last.time)
      .add("time_step_s", dt)
      .add("stable_time_step_bound_s", solver->stable_time_step())
      .add("wall_time_s", wall_before + wall) // (a restarted run: of all its runs)
      .add("cell_steps_per_s",
           double(model->total_cells) * double(solver->steps_done() - steps_at_start) / wall)
      .add("energy_balance_error", last.energy_error)
      .add("energy_balance_error_max", monitor.largest_error())
      .add("ranks", (long long)ranks)
      .add("mpi_model", std::string(model->partitioned ? "per rank" : ranks > 1 ? "replicated" : "whole"))
      .add_raw("mesh", mesh_json.str());
    for (const auto &[key, json] : measured)
      summary.add_raw(key, json);
    if (probes)
      summary.add_raw("probes", probes->summary_json());
    if (!rate_checks.empty())
      {
        std::string list;
        for (const auto &r : rate_checks)
          list += std::string(list.empty() ? "" : ", ") +
                  io::JsonObject()
                    .add("interface", r.interface)
                    .add("law", r.law)
                    .add_raw("automatic", r.automatic ? "true" : "false")
                    .add("rate_time_s", r.rate_time)
                    .add("rate_time_steps", r.rate_time / r.dt)
                    .add_raw("step_integrates_law", r.passed ? "true" : "false")
                    .add("largest_difference_at_dt_over_16", r.worst)
                    .add("check_wall_time_s", r.seconds)
                    .add("check", r.text)
                    .str();
        summary.add_raw("rate_step_checks", "[" + list + "]");
      }
    if (initial)
      summary.add_raw("initial_state",
                      io::JsonObject()
                        .add("type", initial->method)
                        .add("wall_time_s", initial->seconds)
                        .add("stored_energy_J", initial->bulk_energy + initial->interface_energy)
                        .add("bulk_energy_J", initial->bulk_energy)
                        .add("interface_energy_J", initial->interface_energy)
                        .add("residual", initial->residual)
                        .add("kinetic_energy_dropped_J", initial->residual_kinetic)
                        .add("relaxation_steps", (long long)initial->steps)
                        .add("note", initial->note)
                        .add("linear_solver", initial->linear_solver)
                        .add("iterations", (long long)initial->iterations)
                        .add_raw("converged", initial->converged ? "true" : "false")
                        .str());
    if (restart)
      summary.add_raw("restarted_from", io::JsonObject()
                                          .add("checkpoint", restart->file)
                                          .add("step", (long long)steps_at_start)
                                          .add("steps_this_run", (long long)(solver->steps_done() - steps_at_start))
                                          .add("wall_time_this_run_s", wall)
                                          .str());
    if (scene.output.checkpoint_interval > 0)
      summary.add_raw("checkpoint", io::JsonObject()
                                      .add("file", checkpoint_path)
                                      .add("interval_s", scene.output.checkpoint_interval)
                                      .add("written", (long long)checkpoints_written)
                                      .add("last_step", checkpoint_step == std::size_t(-1) ? -1LL : (long long)checkpoint_step)
                                      .add("last_time_s", checkpoint_time)
                                      .add("bytes", checkpoint_bytes)
                                      .add("seconds", checkpoint_seconds)
                                      .str());
    if (!stop_message.empty())
      summary.add("message", stop_message);
    else if (!finished_by.empty())
      summary.add("message", "ended early: " + finished_by);
    if (scene.quasi_static)
      {
        // The guard's verdict, and what staged loading did.
        const auto kinetic = quasi_static_guard.verdict(quasi_static_guard.kinetic);
        const auto damping = quasi_static_guard.verdict(quasi_static_guard.damping);
        const std::size_t warnings_before = warnings.size();
        for (auto &w : quasi_static_guard.warnings())
          warnings.push_back(std::move(w));
        const auto &st = solver->staged_statistics();
        if (st.unconverged > 0)
          warnings.push_back(std::to_string(st.unconverged) + " of " + std::to_string(st.stages) +
                             " relaxations ended at 'Maximum relaxation steps' before the "
                             "unbalanced-force ratio reached its tolerance (worst " +
                             dynamics::number_at_most(st.worst_final_ratio) + ")");
        io::JsonObject q;
        q.add("local_damping", local_damping)
          .add("mass_scaling", scene.model.mass_scaling)
          .add("loading", std::string(staged ? "staged" : "continuous"))
          .add("kinetic_energy_limit", quasi_static_guard.limit_of(quasi_static_guard.kinetic))
          .add("kinetic_to_external_work_max_while_loading", kinetic.largest)
          .add("kinetic_to_external_work_max_time_s", kinetic.largest_at)
          .add("damping_work_limit", quasi_static_guard.limit_of(quasi_static_guard.damping))
          .add("damping_to_external_work_max_while_loading", damping.largest)
          .add_raw("within_limits", kinetic.exceeded_at < 0 && damping.exceeded_at < 0 ? "true" : "false")
          .add("unbalanced_force_ratio_last", last.unbalanced_force_ratio);
        if (staged)
          q.add("loading_time_s", solver->loading_time())
            .add("stages", (long long)st.stages)
            .add("relaxation_steps", (long long)st.relaxation_steps)
            .add("longest_relaxation_steps", (long long)st.most_relaxation_steps)
            .add("unconverged_relaxations", (long long)st.unconverged);
        summary.add_raw("quasi_static", q.str());
        for (std::size_t i = warnings_before; i < warnings.size(); ++i)
          std::cerr << "cfm: warning: " << warnings[i] << '\n';
      }
    std::string warning_list = "[";
    for (std::size_t i = 0; i < warnings.size(); ++i)
      warning_list += (i ? ", " : "") + io::json_string(warnings[i]);
    summary.add_raw("warnings", warning_list + "]");
    if (const auto *cs = solver->contact_statistics())
      summary.add_raw("contact", io::JsonObject()
                                   .add("searches", (long long)cs->searches)
                                   .add("candidate_pairs", (long long)cs->candidates)
                                   .add("active_pairs_max", (long long)cs->max_active)
                                   .add("max_penetration_m", cs->max_penetration)
                                   .add("max_penetration_per_edge", cs->max_penetration_per_edge)
                                   .add("friction_work_J", cs->friction_work)
                                   .add("released_interface_edges", (long long)cs->released_edges)
                                   .add("released_interface_energy_J", solver->released_interface_energy())
                                   .add("imported_edges_total", (long long)cs->imported_edges)
                                   .add("seconds", cs->seconds)
                                   .str());
    std::ofstream(dir + "/summary.json") << summary.str() << '\n';
    if (!quiet)
      {
        char buf[256];
        std::snprintf(buf, sizeof buf,
                      "done: %zu steps in %s (%.3g cell-steps/s); energy error %.2e (max %.2e); "
                      "broken %zu of %zu interface points\noutput: %s\n",
                      solver->steps_done() - steps_at_start, format_duration(wall).c_str(),
                      double(model->total_cells) * double(solver->steps_done() - steps_at_start) / wall,
                      last.energy_error, monitor.largest_error(), last.broken,
                      model->total_points, dir.c_str());
        log << buf;
      }
    MPI_Barrier(MPI_COMM_WORLD);
    return exit_code;
  }

  /// Edge lengths normalised by `scale`: min/mean/max and a histogram in bins of
  /// 0.1 (the thesis's Fig 4-9), with the share inside [low, high].
  void print_edge_histogram(const cfm::mesh::Mesh &mesh, const double scale, const char *by)
  {
    std::vector<double> len;
    for (const auto &e : cfm::mesh::edges(mesh))
      {
        const auto &p = mesh.vertices[e.vertex[0]], &q = mesh.vertices[e.vertex[1]];
        len.push_back(std::hypot(q[0] - p[0], q[1] - p[1]) / scale);
      }
    if (len.empty())
      return;
    const double lo = *std::min_element(len.begin(), len.end());
    const double hi = *std::max_element(len.begin(), len.end());
    const double mean = std::accumulate(len.begin(), len.end(), 0.0) / len.size();
    std::printf("edges / %s: min %.4f, mean %.4f, max %.4f (%zu edges)\n", by, lo, mean, hi,
                len.size());
    std::map<long, std::size_t> bins;
    for (const double l : len)
      ++bins[long(std::floor(l * 10))];
    std::size_t most = 0;
    for (const auto &[b, n] : bins)
      most = std::max(most, n);
    for (const auto &[b, n] : bins)
      std::printf("  %4.1f-%4.1f %6.2f %% %s\n", b / 10.0, (b + 1) / 10.0, 100.0 * n / len.size(),
                  std::string(std::size_t(40.0 * n / most), '#').c_str());
  }

  /// The edge-orientation histogram in bins of 10 deg of the undirected angle.
  void print_orientation_histogram(const cfm::mesh::OrientationStatistics &o)
  {
    if (o.edges == 0)
      return;
    std::printf("edge directions (undirected, edges inside regions, not on curves): %s\n",
                orientation_line(o).c_str());
    double most = 0;
    for (const double h : o.histogram)
      most = std::max(most, h);
    for (unsigned b = 0; b < o.histogram.size(); ++b)
      std::printf("  %3u-%3u deg %6.2f %% %s\n", 10 * b, 10 * b + 10, 100 * o.histogram[b],
                  std::string(std::size_t(40.0 * o.histogram[b] / most), '#').c_str());
    if (o.anisotropic())
      std::printf("warning: %s\n", orientation_warning(o).c_str());
  }

  int mesh_stats(const std::string &file, const std::string &unit, const double spacing,
                 const unsigned long seed)
  {
    try
      {
        const double scale = unit == "mm" ? 1e-3 : unit == "cm" ? 1e-2 : unit == "um" ? 1e-6 : 1.0;
        cfm::mesh::ParticleStatistics particles;
        const auto   mesh =
          spacing > 0 ?
            cfm::mesh::generate_particles(file, {spacing, seed, scale}, &particles) :
            cfm::mesh::read_gmsh(resolve_mesh(file, "output/.mesh-cache"), scale);
        // Interface points as a run makes them (model.cc): both ends of every edge
        // between two triangles, if a breakable region is on a side. Without a
        // scene every region counts as breakable (the default Type).
        std::map<std::pair<int, int>, std::size_t> points_between; // surface tags
        std::map<int, std::size_t>                  cells_of;
        std::size_t                                 points = 0;
        for (const auto &e : cfm::mesh::edges(mesh))
          if (e.cell[1] != cfm::mesh::invalid)
            {
              const int a = mesh.cell_region[e.cell[0]], b = mesh.cell_region[e.cell[1]];
              points_between[{std::min(a, b), std::max(a, b)}] += 2;
              points += 2;
            }
        for (const int r : mesh.cell_region)
          ++cells_of[r];
        print_statistics(cfm::mesh::statistics(mesh), points, scale, std::cout,
                         " (2 per interior edge, every region breakable)");
        for (const auto &[name, tag] : mesh.surface_tags)
          std::cout << "  physical surface '" << name << "' (tag " << tag << "): " << cells_of[tag]
                    << " cells, " << points_between[{tag, tag}] << " interface points inside\n";
        for (const auto &[pair, n] : points_between)
          if (pair.first != pair.second)
            std::cout << "  between '" << mesh.surface_name(pair.first) << "' and '"
                      << mesh.surface_name(pair.second) << "': " << n << " interface points\n";
        for (const auto &[name, tag] : mesh.curve_tags)
          std::cout << "  physical curve '" << name << "' (tag " << tag << ")\n";
        std::cout << std::flush;
        if (spacing > 0)
          {
            std::printf("particles (thesis 4.4.1): d_l %g, seed %lu: n_insert %zu (%zu on the "
                        "boundary), n_max %.1f (Eq 4-24: S_D %.6g, P_D %.6g), n_insert/n_max "
                        "%.3f\n",
                        spacing, seed, particles.n_insert, particles.n_boundary, particles.n_max,
                        particles.area, particles.perimeter,
                        double(particles.n_insert) / particles.n_max);
            print_edge_histogram(mesh, spacing * scale, "d_l");
          }
        else
          print_edge_histogram(mesh, cfm::mesh::statistics(mesh).edge_mean, "mean edge");
        print_orientation_histogram(cfm::mesh::orientation_statistics(mesh));
        if (mesh.surface_tags.size() > 1)
          for (const auto &[name, tag] : mesh.surface_tags)
            if (const auto o = cfm::mesh::orientation_statistics(mesh, {tag}); o.edges > 0)
              std::printf("  surface '%s': %s%s\n", name.c_str(), orientation_line(o).c_str(),
                          o.anisotropic() ? " (anisotropic)" : "");
        return 0;
      }
    catch (const std::exception &e)
      {
        std::cerr << "cfm: error: " << e.what() << '\n';
        return 2;
      }
  }
} // namespace

int main_without_mpi(int argc, char **argv);

namespace
{
  int calibrate_command(const std::vector<std::string> &args)
  {
    if (args.size() == 1 && args[0] == "--help-parameters")
      {
        std::cout << cfm::calibration::documented_calibration_parameters();
        return 0;
      }
    std::string prm, output;
    for (std::size_t i = 0; i < args.size(); ++i)
      if (args[i] == "--output" && i + 1 < args.size())
        output = args[++i];
      else if (prm.empty() && !args[i].empty() && args[i][0] != '-')
        prm = args[i];
      else
        return usage();
    if (prm.empty())
      return usage();
    try
      {
        return cfm::calibration::calibrate(cfm::calibration::read_calibration(prm, output));
      }
    catch (const cfm::io::InputError &e)
      {
        std::cerr << "cfm: error: " << e.what() << '\n';
        return 2;
      }
  }

  /// `cfm reproduce CASE [--quick] [--output DIR] [--prm-dir DIR]`; args[0] is
  /// "reproduce". R5 starts its runs as processes of their own, so main() calls it
  /// before MPI_Init, as `calibrate`.
  int reproduce_command(const std::vector<std::string> &args)
  {
    bool        quick = false;
    std::string output, prm_directory = "prm";
    for (std::size_t i = 2; i < args.size(); ++i)
      if (args[i] == "--quick")
        quick = true;
      else if (args[i] == "--output" && i + 1 < args.size())
        output = args[++i];
      else if (args[i] == "--prm-dir" && i + 1 < args.size())
        prm_directory = args[++i];
      else
        {
          std::cerr << "cfm reproduce: unknown argument '" << args[i]
                    << "' (allowed: --quick, --output DIR, --prm-dir DIR)\n";
          return 2;
        }
    if (args[1] != "R1" && args[1] != "R2" && args[1] != "R5" && args[1] != "R6")
      {
        std::cerr << "cfm reproduce: unknown case '" << args[1]
                  << "' (available: R1, R2, R5, R6; R3, R4 through ./cfm reproduce R3|R4)\n";
        return 2;
      }
    // A quick R5 keeps its runs apart from the full one's: the same run names with
    // another end time would overwrite an hour of runs.
    const auto dir = !output.empty()                ? output :
                     (args[1] == "R5" || args[1] == "R6") && quick ?
                                                      "output/reproduce/" + args[1] + "-quick" :
                                                      "output/reproduce/" + args[1];
    try
      {
        // R1 on several ranks: the per-rank model (rank 0 makes the mesh and
        // sends the parts), every rank the same report; rank 0 writes a report
        // (R2 is computed whole on each rank).
        const cfm::scenes::PartBuilder part = [](const cfm::mesh::Mesh *whole, const cfm::model::ModelSpec &spec) {
          return cfm::model::build_part(whole, spec, cfm::dynamics::solver_communicator());
        };
        const bool on_ranks = cfm::dynamics::mpi_size() > 1;
        const auto report = args[1] == "R1" ? cfm::scenes::reproduce_r1(quick, part) :
                            args[1] == "R2" ? cfm::scenes::reproduce_r2(dir) :
                            args[1] == "R6" ? cfm::scenes::reproduce_r6(dir, prm_directory, quick) :
                                              cfm::scenes::reproduce_r5(dir, prm_directory, quick);
        if (!on_ranks || cfm::dynamics::mpi_rank() == 0)
          {
            report.write(dir);
            std::ifstream md(dir + "/report.md");
            std::cout << md.rdbuf() << "\nwritten: " << dir << "/report.json, report.md\n";
          }
        return report.all_pass() ? 0 : 1;
      }
    catch (const cfm::calibration::Interrupted &)
      {
        std::cerr << "cfm reproduce: interrupted; the finished runs are kept in " << dir
                  << "/runs, run the same command again to go on\n";
        return 130;
      }
    catch (const std::exception &e)
      {
        std::cerr << "cfm reproduce " << args[1] << ": error: " << e.what() << '\n';
        return 2;
      }
  }
} // namespace

namespace
{
  /// Several ranks on one machine share its cores: each rank's OpenMP threads
  /// (MUMPS's and CHOLMOD's) are limited to its share, unless OMP_NUM_THREADS
  /// says otherwise. Left alone, every rank starts one thread per core: the
  /// static start of R1 on 2 ranks of 2 cores took 4.3 s instead of 3.0 s.
  void share_cores_between_ranks()
  {
    if (std::getenv("OMP_NUM_THREADS"))
      return;
    MPI_Comm node;
    MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, 0, MPI_INFO_NULL, &node);
    int here = 1;
    MPI_Comm_size(node, &here);
    MPI_Comm_free(&node);
    if (here > 1)
      omp_set_num_threads(std::max(1, int(std::thread::hardware_concurrency()) / here));
  }
} // namespace

int main(int argc, char **argv)
{
  // A calibration starts each laboratory run as a process of its own: it runs
  // outside MPI (Open MPI does not support fork/exec from an initialised process).
  if (argc >= 2 && std::string(argv[1]) == "calibrate")
    return calibrate_command(std::vector<std::string>(argv + 2, argv + argc));
  if (argc >= 3 && std::string(argv[1]) == "reproduce" &&
      (std::string(argv[2]) == "R5" || std::string(argv[2]) == "R6"))
    return reproduce_command(std::vector<std::string>(argv + 1, argv + argc));
  // Every other command runs under MPI (a lone process is a world of one rank).
  MPI_Init(&argc, &argv);
  share_cores_between_ranks();
  const int code = main_without_mpi(argc, argv);
  MPI_Finalize();
  return code;
}

int main_without_mpi(int argc, char **argv)
{
  std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty())
    return usage();
  const std::string command = args[0];
  if (command == "--help-parameters" ||
      (command == "run" && args.size() > 1 && args[1] == "--help-parameters"))
    {
      std::cout << cfm::io::documented_parameters();
      return 0;
    }
  if (command == "run")
    {
      std::string prm, output, restart;
      bool        quiet = false, strict = false;
      std::vector<std::string> settings;
      for (std::size_t i = 1; i < args.size(); ++i)
        {
          if (args[i] == "--output" && i + 1 < args.size())
            output = args[++i];
          else if (args[i] == "--restart" && i + 1 < args.size())
            restart = args[++i];
          else if (args[i] == "--set" && i + 1 < args.size())
            settings.push_back(args[++i]);
          else if (args[i] == "--quiet")
            quiet = true;
          else if (args[i] == "--strict")
            strict = true;
          else if (!args[i].empty() && args[i][0] != '-' && prm.empty())
            prm = args[i];
          else
            {
              std::cerr << "cfm run: unknown argument '" << args[i] << "'\n";
              return usage();
            }
        }
      if (prm.empty())
        return usage();
      return run(prm, output, quiet, strict, settings, restart);
    }
  if (command == "bench")
    {
      const bool quick = std::find(args.begin(), args.end(), "--quick") != args.end();
      // --mesh K (development): time only the K-th mesh (0, 1, 2), no order study.
      int        only  = -1;
      const auto mesh  = std::find(args.begin(), args.end(), "--mesh");
      if (mesh != args.end() && mesh + 1 != args.end())
        only = std::atoi((mesh + 1)->c_str());
      // --scaling [CELLS]: the projected strong scaling from METIS partitions of a
      // CELLS-cell mesh (default 1e7) into 2 ... 1024 parts.
      // --scaling-ranks (under mpirun -np N; ./cfm bench --scaling runs it for N =
      // 1, 2, 4, 8): the 1e6-cell mesh on N ranks of the per-rank model.
      if (std::find(args.begin(), args.end(), "--scaling-ranks") != args.end())
        return cfm::app::bench_ranks("output/bench");
      const auto scaling = std::find(args.begin(), args.end(), "--scaling");
      if (scaling != args.end())
        {
          double cells = 1e7;
          if (scaling + 1 != args.end() && std::atof((scaling + 1)->c_str()) > 0)
            cells = std::atof((scaling + 1)->c_str());
          return cfm::app::bench_scaling(cells, "output/bench");
        }
      return cfm::app::bench(quick, only, "output/bench");
    }
  if (command == "reproduce" && args.size() >= 2)
    return reproduce_command(args);
  if (command == "params" && (args.size() == 2 || (args.size() == 4 && args[2] == "--output")))
    return cfm::app::params(args[1], args.size() == 4 ? args[3] : "");
  if (command == "law")
    return cfm::app::law_tool(args);
  if (command == "mesh-stats" && args.size() >= 2)
    {
      std::string   unit = "m";
      double        spacing = 0;
      unsigned long seed    = 1;
      for (std::size_t i = 2; i + 1 < args.size(); i += 2)
        if (args[i] == "--unit")
          unit = args[i + 1];
        else if (args[i] == "--particles")
          spacing = std::atof(args[i + 1].c_str());
        else if (args[i] == "--seed")
          seed = std::strtoul(args[i + 1].c_str(), nullptr, 10);
        else
          return usage();
      if ((args.size() % 2) != 0 || (spacing <= 0 && std::find(args.begin(), args.end(), "--particles") != args.end()))
        return usage();
      return mesh_stats(args[1], unit, spacing, seed);
    }
  return usage();
}
