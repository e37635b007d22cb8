// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// Energy audit: where does a run create energy? Steps a scene with every step
// measured and, per interface point and step, compares the trapezoidal work of its
// traction over the jump increment with the change of its stored + dissipated
// energy. The mismatch is summed by the point's state (intact / damaged / broken,
// open / closed / crossing delta_n = 0, or a change of state in the step), so that
// a non-conservative branch of the law shows as the category that grows.
//   cfm-energy-audit SCENE.prm [report interval in steps]
#include <cfm/dynamics/explicit_solver.h>
#include <cfm/io/scene.h>
#include <cfm/mesh/mesh.h>
#include <cfm/model/model.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <mpi.h>
#include <filesystem>
#include <string>
#include <vector>

using namespace cfm;

int main(int argc, char **argv)
{
  if (argc < 2)
    {
      std::fprintf(stderr, "usage: cfm-energy-audit SCENE.prm [report every N steps]\n");
      return 2;
    }
  MPI_Init(&argc, &argv);
  const long every = argc > 2 ? std::atol(argv[2]) : 5000;
  auto       scene = io::read_scene(argv[1], "/tmp/cfm-energy-audit");
  auto       mesh_file = scene.mesh_file;
  if (std::filesystem::path(mesh_file).extension() == ".geo")
    mesh_file = mesh::mesh_geo_file(mesh_file, "/tmp/cfm-energy-audit-meshes", scene.geometry_parameters);
  const auto mesh  = mesh::read_gmsh(mesh_file, scene.length_unit);
  const auto model = model::build_model(mesh, scene.model);
  const double end_time = scene.solver.end_time;
  dynamics::ExplicitSolver solver(model, std::move(scene.solver));
  const std::size_t np = model.n_interface_points;
  const long        n_steps = long(std::ceil(end_time / solver.time_step()));

  enum { intact, damaged, broken };
  const char *state_name[] = {"intact", "damaged", "broken"};
  const char *phase_name[] = {"open", "closed", "crossing"};
  // 9 state x phase categories, then: became damaged, became broken.
  std::vector<double> created(11, 0.0), events(11, 0.0);
  auto state_of = [&](std::size_t p, const laws::PointHistory &h) {
    if (h.broken)
      return int(broken);
    return model.laws[model.point_law[p]]->damage(h) > 0 ? int(damaged) : int(intact);
  };
  std::vector<double> jump0, traction0, jump1, traction1;
  std::vector<double> psi0(np), dis0(np);
  std::vector<int>    st0(np);
  auto energies = [&](const std::vector<double> &jump, std::vector<double> &psi,
                      std::vector<double> &dis, std::vector<int> &st) {
    for (std::size_t p = 0; p < np; ++p)
      {
        const auto &law = *model.laws[model.point_law[p]];
        auto        h   = solver.history(p);
        law.evaluate(jump[2 * p], jump[2 * p + 1], solver.time_step(), h); // as the next step will
        psi[p] = model.point_area[p] * law.stored_energy(jump[2 * p], jump[2 * p + 1], h);
        dis[p] = model.point_area[p] * h.dissipated;
        st[p]  = state_of(p, h);
      }
  };
  solver.interface_fields(jump0, traction0);
  energies(jump0, psi0, dis0, st0);
  std::vector<double> psi1(np), dis1(np);
  std::vector<int>    st1(np);
  double              max_error = 0;
  for (long n = 0; n <= n_steps; ++n)
    {
      solver.step(true);
      const auto &ms = solver.measurements();
      max_error      = std::max(max_error, ms.energy_error);
      solver.interface_fields(jump1, traction1);
      energies(jump1, psi1, dis1, st1);
      for (std::size_t p = 0; p < np; ++p)
        {
          const double dn0 = jump0[2 * p], dn1 = jump1[2 * p];
          const double work = model.point_area[p] * 0.5 *
                              ((traction0[2 * p] + traction1[2 * p]) * (dn1 - dn0) +
                               (traction0[2 * p + 1] + traction1[2 * p + 1]) *
                                 (jump1[2 * p + 1] - jump0[2 * p + 1]));
          const double c = (psi1[p] + dis1[p]) - (psi0[p] + dis0[p]) - work;
          int          k;
          if (st1[p] != st0[p])
            k = st1[p] == broken ? 10 : 9;
          else
            k = 3 * st0[p] + ((dn0 >= 0) == (dn1 >= 0) ? (dn0 >= 0 ? 0 : 1) : 2);
          created[k] -= c; // > 0: the point gave the bodies more than it lost
          events[k] += 1;
        }
      std::swap(jump0, jump1), std::swap(traction0, traction1), std::swap(psi0, psi1),
        std::swap(dis0, dis1), std::swap(st0, st1);
      if (n % every == 0 || n == n_steps)
        {
          const double input = ms.initial_energy + ms.external_work;
          std::printf("step %ld t %.4g us  W_ext %.4e J  error %.3e (max %.3e) broken %zu damaged %zu"
                      "  K %.3e Ub %.3e Ui %.3e D %.3e\n",
                      n, 1e6 * ms.time, input, ms.energy_error, max_error, ms.broken, ms.damaged,
                      ms.kinetic, ms.bulk_elastic, ms.interface_elastic, ms.interface_dissipated);
          double total = 0;
          for (int k = 0; k < 11; ++k)
            {
              total += created[k];
              if (events[k] == 0)
                continue;
              const std::string name =
                k < 9 ? std::string(state_name[k / 3]) + " " + phase_name[k % 3] :
                        (k == 9 ? "became damaged" : "became broken");
              std::printf("   %-18s created %+.4e J  (%.3g %% of W_ext) over %.3g point-steps\n",
                          name.c_str(), created[k], 100 * created[k] / std::max(1e-300, input),
                          events[k]);
            }
          std::printf("   %-18s created %+.4e J  (%.3g %% of W_ext)\n", "all points", total,
                      100 * total / std::max(1e-300, input));
          std::fflush(stdout);
        }
    }
  return 0;
}
