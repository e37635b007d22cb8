// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// ./cfm bench: throughput of the explicit loop against the machine's bandwidth.
#include <cfm/dynamics/explicit_solver.h>
#include <cfm/dynamics/parallel.h>
#include <cfm/io/output.h>
#include <cfm/laws/cfm_law.h>
#include <cfm/mesh/distributed.h>
#include <cfm/model/distributed_model.h>
#include <cfm/mesh/mesh.h>
#include <cfm/model/model.h>

#include <malloc.h>
#include <mpi.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <optional>
#include <vector>

namespace cfm::app
{
  namespace
  {
    using Clock = std::chrono::steady_clock;

    double stream_triad_GBps()
    {
      const std::size_t   n = std::size_t(1) << 25; // 3 x 256 MiB, far beyond cache
      std::vector<double> a(n, 0.0), b(n, 1.0), c(n, 2.0);
      double              best = 0;
      for (int r = 0; r < 5; ++r)
        {
          const auto   t0 = Clock::now();
          const double s  = 1.0 + r * 1e-3;
          for (std::size_t i = 0; i < n; ++i)
            a[i] = b[i] + s * c[i];
          const double t = std::chrono::duration<double>(Clock::now() - t0).count();
          best           = std::max(best, 3.0 * 8.0 * n / t / 1e9); // STREAM counts 24 B
        }
      volatile double sink = a[n / 2];
      (void)sink;
      return best;
    }

    std::string square_geo(const std::string &dir, const double h)
    {
      std::filesystem::create_directories(dir);
      char name[256];
      std::snprintf(name, sizeof name, "%s/bench_square_h%.6g.geo", dir.c_str(), h);
      std::ofstream geo(name);
      geo << "h = " << h << ";\n"
          << "Point(1) = {0, 0, 0, h}; Point(2) = {1, 0, 0, h}; Point(3) = {1, 1, 0, h};"
             " Point(4) = {0, 1, 0, h};\n"
             "Line(1) = {1, 2}; Line(2) = {2, 3}; Line(3) = {3, 4}; Line(4) = {4, 1};\n"
             "Curve Loop(1) = {1, 2, 3, 4}; Plane Surface(1) = {1};\n"
             "Mesh.Algorithm = 5; Mesh.RandomSeed = 1;\n"
             "Physical Surface(\"rock\") = {1};\n"
             "Physical Curve(\"bottom\") = {1}; Physical Curve(\"right\") = {2};\n"
             "Physical Curve(\"top\") = {3}; Physical Curve(\"left\") = {4};\n";
      return name;
    }

    // What the loop reads and writes per step, from the arrays the kernels touch
    // (explicit_solver.cc; write-allocate traffic not counted, as in STREAM).
    // Interface pass, per point: 2 dof indices, half an edge's normal, area and
    // length, delta_max and the state byte read, each face's force written (4
    // doubles), delta_max, friction
    // memory and previous slip written back. Cell pass, per plain cell: 6
    // gradients, volume, first dof, 6 gather slots, 1/mass, u and v of 3 nodes
    // read and written, the 6 point forces gathered (and the elasticity when
    // cells differ). Cells that are not plain and shared nodes are few; counted
    // as plain.
    double bytes_per_cell_step(const model::Model &m)
    {
      const double points = m.n_interface_points, cells = m.n_cells;
      const bool   one_material =
        std::adjacent_find(m.cell_region.begin(), m.cell_region.end(),
                           std::not_equal_to<int>()) == m.cell_region.end();
      const double interface_pass = points * (2 * 4 + 8 + 4 + 4 + 8 + 1 + 32 + 3 * 8);
      const double cell_pass =
        cells * (6 * 8 + 8 + 4 + 6 * 4 + 8 + 2 * 48 + 2 * 48 + 6 * 16 + (one_material ? 0 : 24));
      return (interface_pass + cell_pass) / cells;
    }
    // The benchmark's rock: Augig-granite-like CFM parameters (Table 6-7) on a
    // breakable region.
    model::ModelSpec bench_spec()
    {
      model::ModelSpec spec;
      spec.regions = {{"rock", model::RegionType::breakable, {25.8e9, 0.23, 2650}}};
      laws::CohesiveProperties law;
      law.normal_stiffness = 1.95e15;
      law.shear_stiffness  = 1.98e14;
      law.tensile_strength = 24.15e6;
      law.cohesion         = 74.57e6;
      law.friction_angle   = 48.76 * M_PI / 180;
      law.ultimate_opening = laws::ultimate_opening_from_fracture_energy(436, 24.15e6, 1.95e15);
      // Open shear on k_s, as the bench has always run (its throughput is measured).
      spec.interface_materials = {
        {"rock", "rock", laws::make_law("RI", law, {{"Open shear stiffness", "k_s"}})}};
      return spec;
    }

    // The benchmark's load: a small smooth initial velocity (every interface point
    // sees a jump) with the left side held.
    dynamics::SolverSettings bench_settings()
    {
      dynamics::SolverSettings settings;
      settings.end_time = 1;
      settings.initial_velocity[0].emplace("1e-3 * sin(6.28 * y)");
      settings.initial_velocity[1].emplace("1e-3 * cos(6.28 * x)");
      settings.boundary_conditions.push_back({"left", dynamics::BoundaryKind::fixed, {}, {}, {}});
      return settings;
    }
  } // namespace

  // Under mpirun -np 2 (as ./cfm bench launches it) every mesh is timed on rank 0
  // alone and then on both ranks, in the same run.
  int bench(const bool quick, const int only_mesh, const std::string &output)
  {
    int world_rank = 0, world_size = 1;
    MPI_Comm_rank(MPI_COMM_WORLD, &world_rank);
    MPI_Comm_size(MPI_COMM_WORLD, &world_size);
    const bool root  = world_rank == 0;
    double     triad = 0;
    if (root)
      {
        triad = stream_triad_GBps();
        std::printf("STREAM triad (1 core): %.2f GB/s\n", triad);
      }
    MPI_Barrier(MPI_COMM_WORLD);
    const std::string   cache = "output/.mesh-cache";
    std::vector<double> sizes = {0.0152, 0.0048};
    if (!quick || only_mesh == 2)
      sizes.push_back(0.00152);
    if (only_mesh >= 0 && only_mesh < int(sizes.size()))
      sizes = {sizes[only_mesh]};
    std::string runs  = "[";
    std::string order_json = "null";
    bool        first = true;
    for (const double h : sizes)
      {
        std::string msh;
        if (root)
          msh = mesh::mesh_geo_file(square_geo(cache, h), cache);
        MPI_Barrier(MPI_COMM_WORLD);
        if (!root)
          msh = mesh::mesh_geo_file(square_geo(cache, h), cache);
        const auto       mesh = mesh::read_gmsh(msh, 1.0);
        const model::ModelSpec spec = bench_spec();
        const auto model = model::build_model(mesh, spec);
        // About 4e7 cell-steps per timing (a few seconds).
        const std::size_t steps   = std::max<std::size_t>(50, std::size_t(4e7 / model.n_cells));
        const int         repeats = 3;
        const double      bytes   = bytes_per_cell_step(model);

        // What locality is worth: the same mesh with its cells shuffled, 1 rank,
        // timed against the Morton order in the same run (middle mesh only).
        if (sizes.size() > 1 && h == sizes[1])
          {
            auto shuffled_spec              = spec;
            shuffled_spec.random_cell_order = true;
            const auto shuffled = model::build_model(mesh, shuffled_spec);
            double     rate[2]  = {0, 0};
            if (root)
              {
                dynamics::restrict_to_this_rank(true);
                const model::Model *models[2] = {&model, &shuffled};
                for (int which = 0; which < 2; ++which)
                  {
                    std::vector<double> r;
                    for (int k = 0; k < 3; ++k)
                      {
                        dynamics::ExplicitSolver solver(*models[which], bench_settings());
                        const auto t0 = Clock::now();
                        for (std::size_t s2 = 0; s2 < steps; ++s2)
                          solver.step(false);
                        r.push_back(double(model.n_cells) * steps /
                                    std::chrono::duration<double>(Clock::now() - t0).count());
                      }
                    std::sort(r.begin(), r.end());
                    rate[which] = r[1];
                  }
                dynamics::restrict_to_this_rank(false);
                std::printf("cells %8zu  ranks 1  Morton order %.3g, shuffled %.3g cell-steps/s: "
                            "shuffling costs %.2fx\n",
                            model.n_cells, rate[0], rate[1], rate[0] / rate[1]);
                order_json = io::JsonObject()
                               .add("cells", (long long)model.n_cells)
                               .add("morton_cell_steps_per_s", rate[0])
                               .add("shuffled_cell_steps_per_s", rate[1])
                               .add("slowdown", rate[0] / rate[1])
                               .str();
              }
            MPI_Barrier(MPI_COMM_WORLD);
          }

        // 1 rank, 2 ranks on the replicated model, 2 ranks each on its METIS part.
        std::optional<model::Model> part_model;
        if (world_size == 2)
          {
            part_model.emplace(model::build_part(root ? &mesh : nullptr, spec, MPI_COMM_WORLD));
          }
        for (const int configuration : {0, 1, 2})
          {
            const int  ranks    = configuration == 0 ? 1 : 2;
            const bool per_rank = configuration == 2;
            if (ranks > world_size)
              continue;
            const model::Model &timed = per_rank ? *part_model : model;
            const bool takes_part = world_rank < ranks;
            dynamics::restrict_to_this_rank(ranks == 1);
            std::vector<double> rates;
            if (takes_part)
              for (int r = 0; r < repeats; ++r)
                {
                  dynamics::ExplicitSolver solver(timed, bench_settings());
                  if (ranks > 1)
                    MPI_Barrier(MPI_COMM_WORLD);
                  const auto t0 = Clock::now();
                  for (std::size_t k = 0; k < steps; ++k)
                    solver.step(false);
                  if (ranks > 1)
                    MPI_Barrier(MPI_COMM_WORLD);
                  const double t = std::chrono::duration<double>(Clock::now() - t0).count();
                  rates.push_back(double(model.n_cells) * steps / t);
                }
            dynamics::restrict_to_this_rank(false);
            MPI_Barrier(MPI_COMM_WORLD);
            if (!root)
              continue;
            std::sort(rates.begin(), rates.end());
            const double median   = rates[rates.size() / 2];
            const double fraction = median * bytes / (ranks * triad * 1e9);
            std::printf("cells %8zu  interface points %8zu  ranks %d%s  %.3g cell-steps/s (median of "
                        "%d)  %.0f B/cell-step  %.0f %% of %d x triad\n",
                        model.n_cells, model.n_interface_points, ranks,
                        per_rank ? " (per-rank model)" : "", median, repeats, bytes,
                        100 * fraction, ranks);
            io::JsonObject o;
            o.add("cells", (long long)model.n_cells)
              .add("ranks", (long long)ranks)
              .add("mpi_model", std::string(per_rank ? "per rank" : "replicated"))
              .add("interface_points", (long long)model.n_interface_points)
              .add("steps", (long long)steps)
              .add("repeats", (long long)repeats)
              .add("cell_steps_per_s", median)
              .add("cell_steps_per_s_min", rates.front())
              .add("cell_steps_per_s_max", rates.back())
              .add("bytes_per_cell_step", bytes)
              .add("bandwidth_fraction", fraction);
            runs += (first ? "\n  " : ",\n  ") + o.str();
            first = false;
          }
      }
    runs += "\n]";

    // Contact: the middle mesh with every interface broken -- ~1e5 loose fragments
    // under gravity on a fixed bottom, all their faces in contact from the first
    // step (paired faces excluded from each other until they separate). One rank.
    // Reported: contact seconds per step per fragment, and the step's cost against
    // the same mesh intact without contact, same run.
    std::string contact_json = "null";
    if (root && (only_mesh < 0 || only_mesh == 1))
      {
        dynamics::restrict_to_this_rank(true);
        const auto msh  = mesh::mesh_geo_file(square_geo(cache, 0.0048), cache);
        const auto mesh = mesh::read_gmsh(msh, 1.0);
        const auto intact = model::build_model(mesh, bench_spec());
        auto       loose  = intact;
        loose.initially_broken.assign(loose.n_interface_points, 1);
        auto settings = [](const bool contact) {
          dynamics::SolverSettings s;
          s.end_time   = 1;
          s.body_force = {0, -9.81};
          s.contact    = contact;
          s.contact_friction_angle = 30 * M_PI / 180;
          s.boundary_conditions.push_back({"bottom", dynamics::BoundaryKind::fixed, {}, {}, {}});
          return s;
        };
        const std::size_t steps = 200;
        double            seconds[2] = {0, 0}, contact_seconds = 0;
        std::size_t       searches = 0, candidates = 0, active = 0, released = 0;
        for (int which = 0; which < 2; ++which)
          {
            std::vector<double> t;
            for (int r = 0; r < 3; ++r)
              {
                dynamics::ExplicitSolver solver(which ? loose : intact, settings(which == 1));
                solver.step(false); // the first step (broken faces join contact) untimed
                const double before = which ? solver.contact_statistics()->seconds : 0.0;
                const auto   t0     = Clock::now();
                for (std::size_t k = 0; k < steps; ++k)
                  solver.step(false);
                t.push_back(std::chrono::duration<double>(Clock::now() - t0).count());
                if (which)
                  {
                    const auto *cs  = solver.contact_statistics();
                    contact_seconds = cs->seconds - before, searches = cs->searches;
                    candidates = cs->candidates, active = cs->max_active, released = cs->released_edges;
                  }
              }
            std::sort(t.begin(), t.end());
            seconds[which] = t[1];
          }
        dynamics::restrict_to_this_rank(false);
        const double per_fragment = contact_seconds / steps / double(loose.n_cells);
        std::printf("contact: %zu loose fragments, %zu steps: %.3g s per step per fragment in "
                    "contact (%.3g s of %.3g s), step %.2fx the intact mesh without contact; "
                    "%zu searches, %zu candidate pairs, %zu active pairs at most\n",
                    loose.n_cells, steps, per_fragment, contact_seconds, seconds[1],
                    seconds[1] / seconds[0], searches, candidates, active);
        contact_json = io::JsonObject()
                         .add("fragments", (long long)loose.n_cells)
                         .add("steps", (long long)steps)
                         .add("contact_s_per_step_per_fragment", per_fragment)
                         .add("contact_fraction_of_step", contact_seconds / seconds[1])
                         .add("step_cost_vs_intact_without_contact", seconds[1] / seconds[0])
                         .add("searches", (long long)searches)
                         .add("candidate_pairs", (long long)candidates)
                         .add("active_pairs_max", (long long)active)
                         .add("released_interface_edges", (long long)released)
                         .str();
      }
    if (root)
      {
        io::JsonObject result;
        result.add("stream_triad_GBps", triad)
          .add_raw("runs", runs)
          .add_raw("cell_order", order_json)
          .add_raw("contact", contact_json)
          .add("note", std::string("bandwidth_fraction is relative to ranks x the one-core "
                                   "triad; cell_steps_per_s is the median of the repeats"));
        std::filesystem::create_directories(output);
        std::ofstream(output + "/bench.json") << result.str() << '\n';
        std::printf("written: %s/bench.json\n", output.c_str());
      }
    return 0;
  }
} // namespace cfm::app

namespace cfm::app
{
  // ./cfm bench --scaling: a projected strong-scaling curve for a cluster, from
  // METIS partitions of a large mesh computed here (issue 11 item 7). What a rank
  // does per step is measured on this machine (one rank, the RI bench's rock, on
  // a 1e5 and a 1e6 cell mesh); what it exchanges follows from its partition's
  // cut faces; the network is a latency-bandwidth model (doc/performance.md
  // "Scaling").
  int bench_scaling(const double target_cells, const std::string &output)
  {
    int world_rank = 0;
    MPI_Comm_rank(MPI_COMM_WORLD, &world_rank);
    if (world_rank != 0)
      return 0; // one process computes the partitions
    dynamics::restrict_to_this_rank(true);
    const std::string cache = "output/.mesh-cache";
    // Delaunay cells per unit square at size h: 115,240 at h = 0.0048, so
    // 2.655 / h^2.
    const auto h_for = [](const double cells) { return std::sqrt(2.655 / cells); };

    // The per-rank rate: one rank on the bench's 1e5 and 1e6 meshes.
    double measured_cells[2], measured_rate[2];
    const double sizes[2] = {0.0048, 0.00152};
    for (int k = 0; k < 2; ++k)
      {
        const auto mesh  = mesh::read_gmsh(mesh::mesh_geo_file(square_geo(cache, sizes[k]), cache), 1.0);
        const auto model = model::build_model(mesh, bench_spec());
        const std::size_t steps = std::max<std::size_t>(30, std::size_t(4e7 / model.n_cells));
        std::vector<double> r;
        for (int repeat = 0; repeat < 3; ++repeat)
          {
            dynamics::ExplicitSolver solver(model, bench_settings());
            const auto t0 = Clock::now();
            for (std::size_t s = 0; s < steps; ++s)
              solver.step(false);
            r.push_back(double(model.n_cells) * steps /
                        std::chrono::duration<double>(Clock::now() - t0).count());
          }
        std::sort(r.begin(), r.end());
        measured_cells[k] = double(model.n_cells), measured_rate[k] = r[1];
        std::printf("one rank, %.0f cells: %.3g cell-steps/s (median of 3)\n", measured_cells[k],
                    measured_rate[k]);
      }
    // Between the two meshes the rate interpolated in log(cells), constant outside.
    const auto rate = [&](const double cells) {
      if (cells <= measured_cells[0])
        return measured_rate[0];
      if (cells >= measured_cells[1])
        return measured_rate[1];
      const double t = std::log(cells / measured_cells[0]) / std::log(measured_cells[1] / measured_cells[0]);
      return measured_rate[0] * std::pow(measured_rate[1] / measured_rate[0], t);
    };

    const auto t0   = Clock::now();
    const auto msh  = mesh::mesh_geo_file(square_geo(cache, h_for(target_cells)), cache);
    const auto mesh = mesh::read_gmsh(msh, 1.0);
    const double t_mesh = std::chrono::duration<double>(Clock::now() - t0).count();
    const mesh::CellGraph graph(mesh);
    const double n = double(graph.cells());
    std::printf("mesh: %.0f cells (%.0f s to mesh and read)\n", n, t_mesh);

    // The network: latency alpha per message, bandwidth beta per rank (an
    // InfiniBand EDR cluster: ~1-2 us MPI latency, 12 GB/s; taken as 2 us, 10 GB/s).
    // Per step two exchanges with each neighbouring part (displacements in,
    // forces out), 32 B per cut face each way (4 doubles).
    const double alpha = 2e-6, beta = 10e9, bytes_per_cut_face = 32;
    const double t_one = n / rate(n);
    std::string  rows  = "[";
    std::printf("%6s %10s %9s %8s %6s %12s %10s %9s %8s %9s %13s\n", "parts", "cells/part",
                "cut/part", "cut max", "nbrs", "halo B/step", "t_compute", "t_comm", "speedup",
                "efficiency", "flat-rate eff");
    for (unsigned parts = 2; parts <= 1024; parts *= 2)
      {
        const auto   tp    = Clock::now();
        const auto   part  = graph.partition(parts);
        const double t_par = std::chrono::duration<double>(Clock::now() - tp).count();
        const auto   s     = graph.statistics(part, parts);
        const double halo  = bytes_per_cut_face * double(s.most_cut); // sent per step (= received)
        const double t_compute = double(s.largest_part) / rate(double(s.largest_part));
        const double t_comm    = 2 * s.most_neighbours * alpha + 2 * halo / beta;
        const double speedup   = t_one / (t_compute + t_comm);
        // The same with every part at the large mesh's rate: what the exchange
        // alone costs, without the cache's gain on small parts.
        const double t_flat       = double(s.largest_part) / measured_rate[1];
        const double speedup_flat = (n / measured_rate[1]) / (t_flat + t_comm);
        std::printf("%6u %10zu %9.0f %8zu %6u %12.0f %9.2es %8.2es %8.1f %8.0f %% %11.0f %%   "
                    "(METIS %.0f s)\n",
                    parts, s.largest_part, s.mean_cut, s.most_cut, s.most_neighbours, halo,
                    t_compute, t_comm, speedup, 100 * speedup / parts, 100 * speedup_flat / parts,
                    t_par);
        std::fflush(stdout);
        rows += std::string(parts == 2 ? "\n  " : ",\n  ") +
                io::JsonObject()
                  .add("parts", (long long)parts)
                  .add("largest_part_cells", (long long)s.largest_part)
                  .add("smallest_part_cells", (long long)s.smallest_part)
                  .add("mean_cut_faces", s.mean_cut)
                  .add("most_cut_faces", (long long)s.most_cut)
                  .add("most_neighbours", (long long)s.most_neighbours)
                  .add("mean_neighbours", s.mean_neighbours)
                  .add("halo_bytes_per_step", halo)
                  .add("t_compute_s", t_compute)
                  .add("t_comm_s", t_comm)
                  .add("speedup", speedup)
                  .add("speedup_at_large_mesh_rate", speedup_flat)
                  .add("metis_s", t_par)
                  .str();
      }
    rows += "\n]";
    const auto pair = [](const double *x) {
      char text[64];
      std::snprintf(text, sizeof text, "[%.6g, %.6g]", x[0], x[1]);
      return std::string(text);
    };
    std::filesystem::create_directories(output);
    std::ofstream(output + "/scaling.json")
      << io::JsonObject()
           .add("cells", (long long)n)
           .add_raw("measured_cells", pair(measured_cells))
           .add_raw("measured_cell_steps_per_s", pair(measured_rate))
           .add("latency_s", alpha)
           .add("bandwidth_B_per_s", beta)
           .add("bytes_per_cut_face", bytes_per_cut_face)
           .add_raw("partitions", rows)
           .str()
      << '\n';
    std::printf("written: %s/scaling.json\n", output.c_str());
    dynamics::restrict_to_this_rank(false);
    return 0;
  }
} // namespace cfm::app

namespace cfm::app
{
  // ./cfm bench --scaling, the measured part (issue 11 item 7): under mpirun -np N,
  // the bench's 1e6-cell square on N ranks of the per-rank model (each rank reads
  // the mesh, METIS parts it, each builds its part): the step rate, and per rank
  // its cells, ghosts, halo values and peak RSS. One entry per rank count is
  // added to output/bench/scaling_ranks.jsonl (the wrapper runs 1, 2, 4, 8).
  int bench_ranks(const std::string &output)
  {
    int rank = 0, ranks = 1;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &ranks);
    const std::string cache = "output/.mesh-cache";
    const double      h     = 0.00152; // 1,143,982 cells
    std::string       msh;
    if (rank == 0)
      msh = mesh::mesh_geo_file(square_geo(cache, h), cache);
    // The mesh (rank 0 reads it and alone holds it whole; each other rank receives
    // its piece) lives only while the part is built, so the RSS in the time loop
    // is the part's. The resident memory after each stage (freed memory handed
    // back first).
    const auto resident = [] {
      malloc_trim(0);
      std::ifstream statm("/proc/self/statm");
      double        size = 0, pages = 0;
      statm >> size >> pages;
      return pages * double(sysconf(_SC_PAGESIZE));
    };
    double                      stage[4] = {0, 0, 0, 0}; // mesh read, distributed, model built, mesh freed
    std::optional<model::Model> model;
    {
      // As `cfm run` does (model::build_part, in its stages): rank 0 reads the
      // mesh, alone builds the serial triangulation and sends each rank its piece.
      const MPI_Comm world = MPI_COMM_WORLD;
      const auto     mesh  = mesh::read_gmsh_root_only(msh, 1.0, &world);
      const auto     spec  = bench_spec();
      stage[0]             = resident();
      if (ranks == 1)
        model.emplace(model::build_model(mesh, spec));
      else
        {
          const auto piece = mesh::distribute_mesh(rank == 0 ? &mesh : nullptr, MPI_COMM_WORLD,
                                                   rank == 0 ? model::partition_weights(mesh, spec) :
                                                               std::vector<unsigned>{});
          stage[1] = resident();
          model.emplace(model::build_model(piece, spec));
          dynamics::count_over_ranks(*model);
        }
      stage[2] = resident();
    }
    stage[3] = resident();
    const double      total_cells = double(ranks == 1 ? model->n_cells : model->total_cells);
    const std::size_t steps       = std::max<std::size_t>(20, std::size_t(2e7 / total_cells * ranks));
    std::vector<double> rates;
    double              loop_resident = 0;
    double              halo_values = 0; // doubles received per step (three exchanges)
    for (int repeat = 0; repeat < 3; ++repeat)
      {
        dynamics::ExplicitSolver solver(*model, bench_settings());
        const auto &p = solver.ranks();
        halo_values = 0;
        for (const auto *e : {&p.displacement, &p.point_force, &p.shared_force})
          if (e->halo)
            halo_values += double(e->halo->ghost_values());
        MPI_Barrier(MPI_COMM_WORLD);
        const auto t0 = Clock::now();
        for (std::size_t k = 0; k < steps; ++k)
          solver.step(false);
        MPI_Barrier(MPI_COMM_WORLD);
        rates.push_back(total_cells * steps / std::chrono::duration<double>(Clock::now() - t0).count());
        loop_resident = std::max(loop_resident, resident()); // the part and a solver
      }
    std::sort(rates.begin(), rates.end());
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    // Per rank: owned cells, ghost cells, owned nodes, ghost nodes, owned points,
    // interface points held, halo doubles per step, peak RSS [B], RSS in the
    // time loop [B], RSS after the stages [B].
    const double mine[13] = {double(model->owned_cells), double(model->n_cells - model->owned_cells),
                            double(model->owned_nodes), double(model->ghost_nodes),
                            double(model->owned_points), double(model->n_interface_points), halo_values,
                            double(usage.ru_maxrss) * 1024, loop_resident,
                            stage[0], stage[1], stage[2], stage[3]};
    constexpr int n_values = 13;
    std::vector<double> all(n_values * std::size_t(ranks));
    MPI_Gather(mine, n_values, MPI_DOUBLE, all.data(), n_values, MPI_DOUBLE, 0, MPI_COMM_WORLD);
    if (rank != 0)
      return 0;
    std::printf("%d rank%s, %.0f cells, per-rank model: %.3g cell-steps/s (median of 3, %zu steps)\n", ranks,
                ranks == 1 ? "" : "s", total_cells, rates[1], steps);
    std::printf("%6s %10s %8s %10s %8s %10s %12s %12s %12s   RSS MB after: mesh read, distributed, part "
                "built, mesh freed\n",
                "rank", "cells", "ghosts", "nodes", "ghost n", "points", "halo B/step", "peak RSS MB",
                "loop RSS MB");
    std::string per_rank = "[";
    for (int r = 0; r < ranks; ++r)
      {
        const double *x = &all[n_values * std::size_t(r)];
        std::printf("%6d %10.0f %8.0f %10.0f %8.0f %10.0f %12.0f %12.0f %12.0f   %.0f, %.0f, %.0f, %.0f\n", r, x[0],
                    x[1], x[2], x[3], x[5], 8 * x[6], x[7] / 1e6, x[8] / 1e6, x[9] / 1e6, x[10] / 1e6,
                    x[11] / 1e6, x[12] / 1e6);
        per_rank += std::string(r == 0 ? "\n    " : ",\n    ") +
                    io::JsonObject()
                      .add("rank", (long long)r)
                      .add("owned_cells", (long long)x[0])
                      .add("ghost_cells", (long long)x[1])
                      .add("owned_nodes", (long long)x[2])
                      .add("ghost_nodes", (long long)x[3])
                      .add("owned_points", (long long)x[4])
                      .add("interface_points_held", (long long)x[5])
                      .add("halo_bytes_received_per_step", 8 * x[6])
                      .add("peak_rss_bytes", x[7])
                      .add("loop_rss_bytes", x[8])
                      .add("rss_after_mesh_read_bytes", x[9])
                      .add("rss_after_distribute_bytes", x[10])
                      .add("rss_after_part_built_bytes", x[11])
                      .add("rss_after_mesh_freed_bytes", x[12])
                      .str();
      }
    per_rank += "\n  ]";
    // One line per rank count, appended: the wrapper's loop fills the file.
    std::filesystem::create_directories(output);
    std::ofstream(output + "/scaling_ranks.jsonl", ranks == 1 ? std::ios::trunc : std::ios::app)
      << io::JsonObject()
           .add("ranks", (long long)ranks)
           .add("cells", (long long)total_cells)
           .add("steps", (long long)steps)
           .add("cell_steps_per_s", rates[1])
           .add("cell_steps_per_s_min", rates[0])
           .add("cell_steps_per_s_max", rates[2])
           .add_raw("per_rank", per_rank)
           .str()
      << '\n';
    std::printf("added to: %s/scaling_ranks.jsonl\n", output.c_str());
    return 0;
  }
} // namespace cfm::app
