// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// Sparse direct solve (CHOLMOD supernodal Cholesky through Eigen). In 2-D a
// nested-dissection Cholesky of a million dofs takes seconds and needs no
// preconditioner tuning, whereas CG with algebraic multigrid struggles with the
// contrast k_t h/E ~ 1e3 between interface and bulk stiffness (doc/design.md).
#include <cfm/dynamics/static_solver.h>

#include <Eigen/CholmodSupport>
#include <Eigen/Sparse>

#include <chrono>
#include <cmath>
#include <stdexcept>

namespace cfm::dynamics
{
  StaticSolution solve_linear_static(const model::Model                            &m,
                                     const std::vector<double>                     &load,
                                     const std::vector<std::pair<unsigned, double>> &constraints)
  {
    const auto        start  = std::chrono::steady_clock::now();
    const std::size_t n_dofs = 2 * m.n_nodes;
    std::vector<int>    free_index(n_dofs, 0);
    std::vector<double> prescribed(n_dofs, 0.0);
    for (const auto &[dof, value] : constraints)
      free_index[dof] = -1, prescribed[dof] = value;
    int n_free = 0;
    for (auto &f : free_index)
      if (f >= 0)
        f = n_free++;

    Eigen::VectorXd rhs(n_free);
    for (std::size_t d = 0; d < n_dofs; ++d)
      if (free_index[d] >= 0)
        rhs[free_index[d]] = load[d];

    std::vector<Eigen::Triplet<double>> triplets;
    triplets.reserve(36 * m.n_cells + 16 * m.n_interface_points);
    auto add = [&](unsigned i, unsigned j, double k) {
      const int fi = free_index[i], fj = free_index[j];
      if (fi < 0)
        return;
      if (fj >= 0)
        {
          if (fj <= fi) // lower triangle only
            triplets.emplace_back(fi, fj, k);
        }
      else
        rhs[fi] -= k * prescribed[j];
    };
    // Bulk: K_e = V B^T C B.
    double Ke[6][6];
    for (std::size_t c = 0; c < m.n_cells; ++c)
      {
        model::cell_stiffness(m, c, Ke);
        for (int r = 0; r < 6; ++r)
          for (int q = 0; q < 6; ++q)
            add(2 * m.cell_nodes[3 * c + r / 2] + r % 2, 2 * m.cell_nodes[3 * c + q / 2] + q % 2,
                Ke[r][q]);
      }
    // Interfaces: K = a (k_t n n^T + k_s s s^T) on [u_B - u_A].
    for (std::size_t p = 0; p < m.n_interface_points; ++p)
      {
        if (m.initially_broken[p])
          continue;
        const auto   law = m.laws[m.point_law[p]]->properties();
        const double nx = m.point_normal[2 * p], ny = m.point_normal[2 * p + 1];
        const double a  = m.point_area[p];
        const double kt = law.normal_stiffness * a, ks = law.shear_stiffness * a;
        const double k[2][2] = {{kt * nx * nx + ks * ny * ny, (kt - ks) * nx * ny},
                                {(kt - ks) * nx * ny, kt * ny * ny + ks * nx * nx}};
        const unsigned node[2] = {m.point_nodes[2 * p], m.point_nodes[2 * p + 1]};
        for (int s = 0; s < 2; ++s)
          for (int t = 0; t < 2; ++t)
            for (int i = 0; i < 2; ++i)
              for (int j = 0; j < 2; ++j)
                add(2 * node[s] + i, 2 * node[t] + j, (s == t ? 1.0 : -1.0) * k[i][j]);
      }
    Eigen::SparseMatrix<double> K(n_free, n_free);
    K.setFromTriplets(triplets.begin(), triplets.end());
    triplets.clear();
    triplets.shrink_to_fit();

    Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>, Eigen::Lower> cholesky;
    cholesky.compute(K);
    if (cholesky.info() != Eigen::Success)
      throw std::runtime_error("static solve: the stiffness matrix is singular; the "
                               "constraints leave a rigid-body motion (or a loose fragment) free");
    const Eigen::VectorXd x = cholesky.solve(rhs);

    StaticSolution s;
    s.free_dofs = n_free;
    s.nonzeros  = K.nonZeros();
    const Eigen::VectorXd r = K.selfadjointView<Eigen::Lower>() * x - rhs;
    s.residual = r.norm() / std::max(rhs.norm(), 1e-300);
    s.displacement.assign(n_dofs, 0.0);
    for (std::size_t d = 0; d < n_dofs; ++d)
      s.displacement[d] = free_index[d] >= 0 ? x[free_index[d]] : prescribed[d];
    s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return s;
  }

  void add_boundary_traction(const model::Model &m, const std::string &name, const double tx,
                             const double ty, std::vector<double> &load)
  {
    const auto &b = m.boundary(name);
    for (std::size_t e = 0; e < b.edge_nodes.size() / 2; ++e)
      {
        const unsigned n0 = b.edge_nodes[2 * e], n1 = b.edge_nodes[2 * e + 1];
        const double  *p0 = &m.reference_position[2 * n0], *p1 = &m.reference_position[2 * n1];
        const double   half = 0.5 * std::hypot(p1[0] - p0[0], p1[1] - p0[1]) * m.thickness;
        load[2 * n0] += tx * half, load[2 * n0 + 1] += ty * half;
        load[2 * n1] += tx * half, load[2 * n1 + 1] += ty * half;
      }
  }
} // namespace cfm::dynamics
