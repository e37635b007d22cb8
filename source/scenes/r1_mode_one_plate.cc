// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// R1 (thesis §6.1.1, Fig 6-2): a centre crack of half-width a in a plate of
// equilateral triangles of side d_p, interfaces unbreakable except the crack (zero
// strength), remote tension sigma_f normal to the crack. The interface force per
// ligament edge m (counted from the tip) against LEFM:
//   Eq 6-4  F_p(m) = sigma_f sqrt(2 a d_p) (sqrt(m) - sqrt(m-1)) C(a/w)
//   Eq 6-2  C(a/w) = sqrt(sec(pi a/2w)) (1 - 0.025 (a/w)^2 + 0.06 (a/w)^4)
//   Eq 6-6  F_p/F_p,max = sqrt(m) - sqrt(m-1)
// It is a static linear problem: one implicit solve.
#include <cfm/dynamics/parallel.h>
#include <cfm/dynamics/static_solver.h>
#include <cfm/mesh/packing.h>
#include <cfm/model/fields.h>
#include <cfm/scenes/reproduce.h>

#include <mpi.h>

#include <cmath>
#include <cstdint>
#include <cstdio>

namespace cfm::scenes
{
  namespace
  {
    /// The node nearest (x, y) of all ranks' owned nodes, ties by node key (the
    /// same node on any rank count): its local index where it is owned, else -1.
    long nearest_owned_node(const model::Model &m, const double x, const double y, const bool spread)
    {
      const std::size_t nodes = m.partitioned ? m.owned_nodes : m.n_nodes;
      double            best  = 1e300;
      std::uint64_t     key   = ~std::uint64_t(0);
      long              node  = -1;
      for (std::size_t n = 0; n < nodes; ++n)
        {
          const double d = std::hypot(m.reference_position[2 * n] - x, m.reference_position[2 * n + 1] - y);
          const std::uint64_t k = n < m.node_key.size() ? m.node_key[n] : n;
          if (d < best || (d == best && k < key))
            best = d, key = k, node = long(n);
        }
      if (!spread)
        return node;
      const MPI_Comm comm = dynamics::solver_communicator();
      double         least = best;
      MPI_Allreduce(MPI_IN_PLACE, &least, 1, MPI_DOUBLE, MPI_MIN, comm);
      std::uint64_t lowest = least == best ? key : ~std::uint64_t(0);
      MPI_Allreduce(MPI_IN_PLACE, &lowest, 1, MPI_UINT64_T, MPI_MIN, comm);
      return least == best && lowest == key ? node : -1;
    }
  } // namespace

  Report reproduce_r1(const bool quick, const PartBuilder &build_part)
  {
    const bool spread = build_part && dynamics::mpi_size() > 1;
    // Thesis inputs: E 18 GPa, nu 0.26, k_t = k_s = 1e8 MPa/mm, d_p 0.4 mm, 61
    // particles along the crack (a = 12.2 mm), boundaries 4a above, 3a in front.
    constexpr double E = 18e9, nu = 0.26, k = 1e8 * 1e9, a = 12.2e-3, sigma_f = 1e6;
    const unsigned   crack_edges = quick ? 31 : 61;
    const double     d  = 2 * a / crack_edges;
    const double     hr = d * std::sqrt(3.0) / 2;
    const unsigned   ligament_edges = unsigned(std::lround(3 * a / d));
    const double     w  = a + ligament_edges * d; // half-width: crack tip to side 3a
    // y = 0 must be an even row line (vertices at x0 + i d, so that the crack tips
    // are vertices): an even number of rows below it.
    const unsigned   half_rows = 2 * unsigned(std::ceil(2 * a / hr));
    const unsigned   rows      = 2 * half_rows;

    // On ranks rank 0 alone makes the mesh and sends each rank its part.
    mesh::Mesh mesh;
    if (!spread || dynamics::mpi_rank() == 0)
      {
        mesh = mesh::equilateral_packing(-w, -(half_rows * hr), unsigned(std::lround(2 * w / d)), rows, d);
        mesh::mark_horizontal_edges(mesh, "crack", 0.0, -a, a);
      }

    model::ModelSpec spec;
    spec.plane_strain = false; // not given; plane stress (C(a/w) is the same)
    spec.thickness    = 1.0;
    spec.regions      = {{"body", model::RegionType::breakable, {E, nu, 2650}}};
    laws::CohesiveProperties springs;
    springs.normal_stiffness = springs.shear_stiffness = k;
    spec.interface_materials = {{"body", "body", laws::make_law("elastic", springs)}};
    spec.precracked_curves   = {"crack"};
    const auto model = spread ? build_part(dynamics::mpi_rank() == 0 ? &mesh : nullptr, spec) :
                                model::build_model(mesh, spec);
    mesh = {};

    // Remote stress sigma_f as a traction on top and bottom; three dofs pinned at
    // the centres of the bottom and top edges remove the rigid-body motion of the
    // self-equilibrated plate (their reactions vanish). On ranks each owner
    // holds its pins; a part's load is complete on its owned nodes (every
    // boundary edge at one is local).
    std::vector<double> load(2 * model.n_nodes, 0.0);
    dynamics::add_boundary_traction(model, "top", 0, sigma_f, load);
    dynamics::add_boundary_traction(model, "bottom", 0, -sigma_f, load);
    std::vector<std::pair<unsigned, double>> pins;
    if (const long bottom = nearest_owned_node(model, 0, -(half_rows * hr), spread); bottom >= 0)
      pins.insert(pins.end(), {{unsigned(2 * bottom), 0.0}, {unsigned(2 * bottom + 1), 0.0}});
    if (const long top = nearest_owned_node(model, 0, half_rows * hr, spread); top >= 0)
      pins.push_back({unsigned(2 * top), 0.0});
    // (On ranks the default cholmod becomes the distributed solver.)
    const auto solution = dynamics::solve_linear_static(model, load, pins);

    // Force per ligament edge: both of its interface points (nodal integration).
    const unsigned n_report = 10;
    auto forces = [&](const std::vector<double> &displacement) {
      std::vector<double> jump;
      model::interface_jumps(model, displacement, jump);
      std::vector<double> force(n_report + 1, 0.0);
      for (std::size_t p = 0; p < model.owned_points; ++p)
        {
          const unsigned na = model.point_nodes[2 * p];
          const double   xa = model.reference_position[2 * na], ya = model.reference_position[2 * na + 1];
          if (std::abs(ya) > 1e-3 * d || std::abs(std::abs(model.point_normal[2 * p + 1]) - 1) > 1e-9)
            continue; // not on the crack line
          // The edge this point belongs to: points 2e, 2e+1 share an edge (model.cc).
          const std::size_t q  = p ^ 1;
          const double xm = 0.5 * (xa + model.reference_position[2 * model.point_nodes[2 * q]]);
          const double r  = std::abs(xm) - a; // distance of the edge centre from the tip
          if (r <= 0)
            continue;
          const int m = int(std::floor(r / d)) + 1;
          if (m > int(n_report))
            continue;
          // Both tips, averaged; T_n = k_t delta_n on the tributary area.
          force[m] += 0.5 * k * jump[2 * p] * model.point_area[p] / spec.thickness;
        }
      if (spread)
        MPI_Allreduce(MPI_IN_PLACE, force.data(), int(force.size()), MPI_DOUBLE, MPI_SUM,
                      dynamics::solver_communicator());
      return force;
    };
    const std::vector<double> force = forces(solution.displacement);

    // The same system through Trilinos's direct solvers (issue 11 item 6), timed
    // in the same run: Amesos's KLU (serial) and MUMPS (distributed) beside
    // CHOLMOD in one process, KLU beside MUMPS on ranks. (CG with ML's AMG stops
    // with AztecOO's "loss of precision" on this system at relative residuals
    // 1e-8 and 1e-10, k_t d/E ~ 2000: not usable here; doc/performance.md
    // "Static solve".)
    struct Other
    {
      const char               *method;
      dynamics::StaticSolution solution;
    };
    std::vector<Other> others;
    for (const char *method : {"amesos-klu", "amesos-mumps"})
      if (method != solution.method)
        {
          dynamics::StaticOptions options;
          options.method    = method;
          options.tolerance = 1e-8;
          others.push_back({method, dynamics::solve_linear_static(model, load, pins, options)});
        }

    const double ratio = a / w;
    const double C = std::sqrt(1 / std::cos(M_PI * a / (2 * w))) *
                     (1 - 0.025 * ratio * ratio + 0.06 * std::pow(ratio, 4)); // Eq 6-2
    const double F_max = sigma_f * std::sqrt(2 * a * d) * C;                      // Eq 6-5
    Report       report;
    report.case_name = "R1";
    report.title     = "Mode-I plate, crack-tip interface forces (thesis §6.1.1, Fig 6-2)";
    for (unsigned m = 1; m <= n_report; ++m)
      {
        const double lefm = std::sqrt(double(m)) - std::sqrt(m - 1.0);
        char         name[64];
        std::snprintf(name, sizeof name, "F_p(m=%u) vs Eq 6-4 [N/m]", m);
        // Eq 6-4 keeps only the near-tip term of the field, valid for r << a. It is
        // judged (10 %, the bound) where the whole edge lies within
        // r <= 0.15 a; beyond, the exact field itself exceeds it by > 10 %, and m = 1
        // straddles the singularity that nodal integration lumps onto the tip node.
        const bool judged = m >= 2 && m * d <= 0.15 * a;
        report.rows.push_back({name, F_max * lefm, force[m], judged ? 0.10 : -1.0,
                               judged ? "near-tip field, r <= 0.15 a" :
                                        (m == 1 ? "first edge: singularity" :
                                                  "r > 0.15 a: near-tip form no longer holds")});
      }
    for (unsigned m = 2; m <= n_report; ++m)
      {
        // The exact field of a centre crack in an infinite plate (Westergaard),
        // sigma_yy = sigma_f x / sqrt(x^2 - a^2), integrated over the edge and scaled
        // by C(a/w): an independent reference that holds at every r. 5 %: one edge
        // is d_p long (discretisation) and C corrects K, not the whole field.
        const double x1 = a + (m - 1) * d, x2 = a + m * d;
        const double westergaard =
          sigma_f * (std::sqrt(x2 * x2 - a * a) - std::sqrt(x1 * x1 - a * a)) * C;
        char name[64];
        std::snprintf(name, sizeof name, "F_p(m=%u) vs exact field [N/m]", m);
        report.rows.push_back({name, westergaard, force[m], 0.05,
                               "Westergaard x C(a/w), independent of the thesis"});
      }
    for (unsigned m = 1; m <= n_report; ++m)
      {
        char name[64];
        std::snprintf(name, sizeof name, "F_p/F_p,max (m=%u)", m);
        report.rows.push_back({name, std::sqrt(double(m)) - std::sqrt(m - 1.0),
                               force[m] / force[1], -1.0, "Eq 6-6, normalised by cfm's own m=1"});
      }
    char buf[512];
    std::snprintf(buf, sizeof buf,
                  "mesh: %zu equilateral triangles of side d_p = %.4g mm (%u along the crack), "
                  "plate %.4g x %.4g mm, a/w = %.4f, C(a/w) = %.5f; %zu interface points; "
                  "k_t d_p/E = %.0f",
                  model.total_cells, d * 1e3, crack_edges, 2 * w * 1e3, 2 * half_rows * hr * 1e3, ratio,
                  C, model.total_points, k * d / E);
    report.notes.push_back(buf);
    std::snprintf(buf, sizeof buf,
                  "implicit solve (%s%s): %zu free dofs, %zu nonzeros, relative residual %.2e, %.2f s",
                  solution.method.c_str(),
                  spread ? (", per-rank model on " + std::to_string(dynamics::mpi_size()) + " ranks").c_str() : "",
                  solution.free_dofs, solution.nonzeros, solution.residual, solution.seconds);
    report.notes.push_back(buf);
    for (const auto &o : others)
      {
        std::snprintf(buf, sizeof buf,
                      "the same solve with Trilinos %s: %u iterations, relative residual %.2e, "
                      "%.2f s (%s %.2f s)",
                      o.method, o.solution.iterations, o.solution.residual, o.solution.seconds,
                      solution.method.c_str(), solution.seconds);
        report.notes.push_back(buf);
        // Its crack-tip force against the first solver's. Direct solves leave
        // relative residuals of 2-3e-9 on this stiff system (k_t d/E ~ 2000:
        // cond(K) ~ 1e7, times the rounding of the assembly): the forces agree to
        // that order, measured 3.3e-9 (KLU) on the quick mesh; 1e-7 allowed.
        std::snprintf(buf, sizeof buf, "F_p(m=2), Trilinos %s vs %s [N/m]", o.method,
                      solution.method.c_str());
        report.rows.push_back({buf, force[2], forces(o.solution.displacement)[2],
                               1e-7,
                               "the same linear system, another solver"});
      }
    report.notes.push_back(
      "not given by the thesis: plane stress, sigma_f applied as a uniform traction on the "
      "top and bottom edges (remote stress), the plate's half-width w = a + 3a rounded to "
      "whole edges, the height 2 x 4a rounded to whole rows");
    report.notes.push_back(
      "F_p(m) is the interface force per unit thickness on ligament edge m (both of its "
      "interface points), averaged over the two crack tips");
    report.notes.push_back(
      "Eq 6-3/6-4 integrate the near-tip field over edge m = [(m-1) d_p, m d_p] from the "
      "tip (the thesis's r = (2m-1) d_p is a typo for the centre (2m-1) d_p/2)");
    return report;
  }
} // namespace cfm::scenes
