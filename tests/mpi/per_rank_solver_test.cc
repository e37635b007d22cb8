// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// A per-rank model's solver on 2 and 4 ranks (issue 11): a breakable square
// beside an elastic strip pulled apart at both ends.
//  - Checkpoints (item 5): each rank's solver saved at 40 % into one parallel
//    HDF5 file, loaded by a fresh solver of its part, continues bit for bit as
//    the uninterrupted solver (every owned node's u and v, every owned point's
//    history, the measurements). A file written on N ranks read on one is refused
//    with the rank counts named.
//  - The energy stop's locator over the ranks: the fastest node, where it is,
//    the kinetic energy and its share near it, the interfaces there and how many
//    failed, as the whole model (replicated on the ranks) finds them.
// Usage: mpirun -np N per_rank_solver_test DIRECTORY
#include <cfm/dynamics/energy_locator.h>
#include <cfm/dynamics/explicit_solver.h>
#include <cfm/dynamics/parallel.h>
#include <cfm/io/checkpoint_file.h>
#include <cfm/model/distributed_model.h>
#include <cfm/model/model.h>

#include "../support/run_helpers.h"
#include "mpi_checks.h"
#include "two_regions_mesh.h"

#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>

using namespace cfm;

namespace
{
  using test::check;
  int rank = 0;

  dynamics::SolverSettings pulled(const double end_time)
  {
    dynamics::SolverSettings s;
    s.end_time = end_time;
    // Both ends pulled out (the rock at 40 m/s, the strip at 20): the rock's cells at its loaded edge tear
    // off at once, the waves break more as they cross (~300 MPa against t_c = 10).
    s.boundary_conditions.push_back(test::condition("left", dynamics::BoundaryKind::velocity, "-40", "0"));
    s.boundary_conditions.push_back(test::condition("right", dynamics::BoundaryKind::velocity, "20", "0"));
    return s;
  }

  void run(dynamics::ExplicitSolver &solver, const std::size_t steps)
  {
    for (std::size_t n = 0; n < steps; ++n)
      solver.step(n % 10 == 9 || n + 1 == steps);
  }
} // namespace

int main(int argc, char **argv)
{
  MPI_Init(&argc, &argv);
  int size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  const std::string file = std::string(argc > 1 ? argv[1] : ".") + "/checkpoint_ranks_" +
                           std::to_string(size) + ".h5";
  {
    const auto       mesh = test::two_regions_mesh(0.04);
    const auto spec = test::two_regions_spec();
    auto m = model::build_part(rank == 0 ? &mesh : nullptr, spec, MPI_COMM_WORLD);

    const double             end_time = 150e-6;
    dynamics::ExplicitSolver whole(m, pulled(end_time));
    const auto steps = std::size_t(end_time / whole.time_step()), saved_at = std::size_t(0.4 * steps);
    dynamics::ExplicitSolver first(m, pulled(end_time));
    run(first, saved_at);
    const auto broken_at_save = first.measurements().broken;
    io::StateArchive save(io::StateArchive::Mode::save);
    first.checkpoint(save);
    io::write_checkpoint(file, save, MPI_COMM_WORLD);
    auto load = io::read_checkpoint(file, MPI_COMM_WORLD);
    dynamics::ExplicitSolver restarted(m, pulled(end_time));
    restarted.checkpoint(load);
    run(restarted, steps - saved_at);
    run(whole, steps);

    const auto &a = whole.measurements(), &b = restarted.measurements();
    if (rank == 0)
      std::printf("%d ranks: %zu steps, saved at %zu; broken %zu at the save, %zu at the end; "
                  "%zu items\n",
                  size, steps, saved_at, broken_at_save, a.broken, save.items().size());
    check(a.broken > broken_at_save, "nothing broke after the save");
    check(std::memcmp(whole.displacement().data(), restarted.displacement().data(),
                      2 * m.owned_nodes * sizeof(double)) == 0,
          "owned nodes' displacements differ");
    check(std::memcmp(whole.velocity().data(), restarted.velocity().data(),
                      2 * m.owned_nodes * sizeof(double)) == 0,
          "owned nodes' velocities differ");
    std::size_t differ = 0;
    for (std::size_t p = 0; p < m.owned_points; ++p)
      {
        const auto ha = whole.history(p), hb = restarted.history(p);
        differ += std::memcmp(&ha, &hb, sizeof ha) != 0;
      }
    check(differ == 0, std::to_string(differ) + " owned points' histories differ");
    for (const auto &[x, y, name] : std::vector<std::tuple<double, double, const char *>>{
           {a.external_work, b.external_work, "external work"},
           {a.bulk_elastic, b.bulk_elastic, "bulk elastic energy"},
           {a.interface_elastic, b.interface_elastic, "interface elastic energy"},
           {a.kinetic, b.kinetic, "kinetic energy"},
           {a.interface_dissipated, b.interface_dissipated, "interface dissipation"},
           {a.boundary_force[0][1], b.boundary_force[0][1], "a reaction"}})
      check(std::memcmp(&x, &y, sizeof x) == 0, std::string(name) + " differs");

    // The locator against the whole model's (replicated on the ranks, gathered):
    // the states agree to round-off (the replicated sums over shared nodes run in
    // another order), so 1e-9 relative; counts exactly.
    const auto whole_model = model::build_model(mesh, spec);
    dynamics::ExplicitSolver replicated(whole_model, pulled(end_time));
    run(replicated, steps);
    replicated.gather_state();
    const double radius = 0.1;
    const auto   expected = dynamics::locate_kinetic_energy(whole_model, replicated, radius);
    const auto   found    = dynamics::locate_kinetic_energy(m, whole, radius);
    auto close = [](double x, double y) { return std::abs(x - y) <= 1e-9 * std::max(std::abs(x), 1e-30); };
    if (rank == 0)
      std::printf("locator: %s\n", found.describe().c_str());
    check(close(found.total, expected.total), "kinetic energy " + std::to_string(found.total) +
                                                " against " + std::to_string(expected.total));
    check(close(found.speed, expected.speed), "speed of the fastest node");
    check(std::abs(found.x - expected.x) < 1e-12 && std::abs(found.y - expected.y) < 1e-12,
          "where the fastest node is");
    check(close(found.share, expected.share), "the share near it");
    check(found.points == expected.points && found.failed == expected.failed &&
            found.interfaces == expected.interfaces,
          "its interfaces: " + found.describe() + " against " + expected.describe());
    check(expected.failed > 0, "the fastest node's points have not failed: pick another scene");
  }
  // Read on one rank alone: refused with both rank counts named.
  if (size > 1)
    {
      MPI_Comm alone;
      MPI_Comm_split(MPI_COMM_WORLD, rank, 0, &alone);
      std::string message;
      try
        {
          io::read_checkpoint(file, alone);
        }
      catch (const std::runtime_error &e)
        {
          message = e.what();
        }
      check(message.find("written on " + std::to_string(size) + " ranks") != std::string::npos &&
              message.find("this run has 1") != std::string::npos,
            "reading on 1 rank: '" + message + "'");
      MPI_Comm_free(&alone);
    }
  MPI_Barrier(MPI_COMM_WORLD);
  if (rank == 0)
    std::remove(file.c_str());
  return test::finish_checks();
}
