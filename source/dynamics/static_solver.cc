// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// Sparse direct solve (CHOLMOD supernodal Cholesky through Eigen). In 2-D a
// nested-dissection Cholesky of a million dofs takes seconds and needs no
// preconditioner tuning, whereas CG with algebraic multigrid struggles with the
// contrast k_t h/E ~ 1e3 between interface and bulk stiffness (doc/design.md).
#include <cfm/dynamics/static_solver.h>
#include <cfm/dynamics/trilinos_solve.h>
#include <cfm/model/fields.h>

#include <Eigen/CholmodSupport>
#include <Eigen/Dense>
#include <Eigen/Sparse>

#include <chrono>
#include <cmath>
#include <stdexcept>

namespace cfm::dynamics
{
  namespace
  {
    const char *const mode_name[3] = {"x translation", "y translation", "rotation"};

    /// The rigid motions the constraints leave free, body by body (bodies: cells
    /// joined by shared nodes or intact interface points). A body's three rigid
    /// modes (x, y translation; rotation about its centroid, scaled by its size)
    /// evaluated at its constrained dofs span a space of rank < 3 when some
    /// combination moves it without touching a constraint. K is then singular and
    /// the static problem has a solution only if the loads do no work on that
    /// motion (else: thrown, naming the body); when they do none, the solution is
    /// defined up to the motion, and one dof per free mode is pinned at 0 to pick
    /// one member of the family. The pinned dofs carry no reaction (the load is
    /// orthogonal to the motion), so the displacement field differs from any other
    /// solution only by a rigid motion. (R6's strip: held in y on two edges, free
    /// in x — a free x translation that CHOLMOD's round-off pivot made 'not
    /// positive definite' on one mesh in five.)
    std::vector<std::pair<unsigned, double>>
    pins_for_free_rigid_modes(const model::Model &m, const std::vector<double> &load,
                              const std::vector<int> &free_index, std::string &note)
    {
      const model::Bodies bodies = model::bodies(m, m.initially_broken);
      const std::size_t   nb     = bodies.count;
      std::vector<unsigned> body_of_node(m.n_nodes, unsigned(-1));
      for (std::size_t c = 0; c < m.n_cells; ++c)
        for (int k = 0; k < 3; ++k)
          body_of_node[m.cell_nodes[3 * c + k]] = bodies.of_cell[c];
      // Centroid and size of each body (its nodes).
      std::vector<double> cx(nb, 0), cy(nb, 0), count(nb, 0), size(nb, 0);
      for (unsigned n = 0; n < m.n_nodes; ++n)
        if (const unsigned b = body_of_node[n]; b != unsigned(-1))
          cx[b] += m.reference_position[2 * n], cy[b] += m.reference_position[2 * n + 1], count[b] += 1;
      for (std::size_t b = 0; b < nb; ++b)
        cx[b] /= std::max(count[b], 1.0), cy[b] /= std::max(count[b], 1.0);
      for (unsigned n = 0; n < m.n_nodes; ++n)
        if (const unsigned b = body_of_node[n]; b != unsigned(-1))
          size[b] = std::max(size[b], std::hypot(m.reference_position[2 * n] - cx[b],
                                                 m.reference_position[2 * n + 1] - cy[b]));
      // The rigid modes' values at dof d: x dof (1, 0, -y'), y dof (0, 1, x'),
      // x', y' relative to the centroid over the size.
      auto row = [&](const unsigned d) {
        const unsigned n = d / 2, b = body_of_node[n];
        const double   s  = size[b] > 0 ? size[b] : 1.0;
        const double   xr = (m.reference_position[2 * n] - cx[b]) / s,
                     yr = (m.reference_position[2 * n + 1] - cy[b]) / s;
        return d % 2 == 0 ? Eigen::Vector3d(1, 0, -yr) : Eigen::Vector3d(0, 1, xr);
      };
      std::vector<Eigen::Matrix3d> gram(nb, Eigen::Matrix3d::Zero());
      std::vector<Eigen::Vector3d> work(nb, Eigen::Vector3d::Zero()), work_scale(nb, Eigen::Vector3d::Zero());
      for (unsigned d = 0; d < 2 * m.n_nodes; ++d)
        {
          if (body_of_node[d / 2] == unsigned(-1))
            continue;
          const Eigen::Vector3d r = row(d);
          const unsigned        b = body_of_node[d / 2];
          if (free_index[d] < 0)
            gram[b] += r * r.transpose();
          else
            work[b] += load[d] * r, work_scale[b] += std::abs(load[d]) * r.cwiseAbs();
        }
      std::vector<std::pair<unsigned, double>> pins;
      constexpr double rank_tolerance = 1e-9;
      for (std::size_t b = 0; b < nb; ++b)
        {
          Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(gram[b]);
          const double largest = std::max(eig.eigenvalues().maxCoeff(), 1.0);
          std::vector<Eigen::Vector3d> free_modes;
          for (int k = 0; k < 3; ++k)
            if (eig.eigenvalues()[k] <= rank_tolerance * largest)
              free_modes.push_back(eig.eigenvectors().col(k));
          if (free_modes.empty())
            continue;
          std::string what;
          for (const auto &mode : free_modes)
            {
              int main_axis = 0;
              mode.cwiseAbs().maxCoeff(&main_axis);
              what += (what.empty() ? "" : ", ") + std::string(mode_name[main_axis]);
              const double w = std::abs(mode.dot(work[b])), scale = mode.cwiseAbs().dot(work_scale[b]);
              if (w > 1e-9 * scale && w > 0)
                throw std::runtime_error(
                  "static solve: the body of cells near (" + std::to_string(cx[b]) + ", " +
                  std::to_string(cy[b]) + ") m can move freely (" + mode_name[main_axis] +
                  ": no prescribed displacement stops it) and its loads push it that way; "
                  "there is no static equilibrium: prescribe a displacement there");
            }
          // Pins: candidate dofs (the x and y dofs of the node nearest the centroid,
          // then of the farthest) taken while they raise the rank.
          unsigned near = unsigned(-1), far = unsigned(-1);
          double   dn = 1e300, df = -1;
          for (unsigned n = 0; n < m.n_nodes; ++n)
            if (body_of_node[n] == b)
              {
                const double r = std::hypot(m.reference_position[2 * n] - cx[b],
                                            m.reference_position[2 * n + 1] - cy[b]);
                if (r < dn)
                  dn = r, near = n;
                if (r > df)
                  df = r, far = n;
              }
          Eigen::Matrix3d g = gram[b];
          int             rank = 3 - int(free_modes.size());
          for (const unsigned d : {2 * near, 2 * near + 1, 2 * far, 2 * far + 1})
            {
              if (rank == 3 || free_index[d] < 0)
                continue;
              const Eigen::Vector3d r  = row(d);
              const Eigen::Matrix3d g2 = g + r * r.transpose();
              Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> e2(g2);
              int r2 = 0;
              for (int k = 0; k < 3; ++k)
                r2 += e2.eigenvalues()[k] > rank_tolerance * std::max(e2.eigenvalues().maxCoeff(), 1.0);
              if (r2 > rank)
                g = g2, rank = r2, pins.emplace_back(d, 0.0);
            }
          note += (note.empty() ? "" : "; ") + std::string("the body near (") +
                  std::to_string(cx[b]) + ", " + std::to_string(cy[b]) + ") m is free in " + what +
                  " (its loads balance): the solution is defined up to that rigid motion, pinned "
                  "at one node";
        }
      return pins;
    }
  } // namespace

  StaticSolution solve_linear_static(const model::Model                            &m,
                                     const std::vector<double>                     &load,
                                     const std::vector<std::pair<unsigned, double>> &constraints,
                                     const StaticOptions                           &options)
  {
    const auto        start  = std::chrono::steady_clock::now();
    const std::size_t n_dofs = 2 * m.n_nodes;
    std::vector<int>    free_index(n_dofs, 0);
    std::vector<double> prescribed(n_dofs, 0.0);
    for (const auto &[dof, value] : constraints)
      free_index[dof] = -1, prescribed[dof] = value;
    std::string pinned_note;
    for (const auto &[dof, value] : pins_for_free_rigid_modes(m, load, free_index, pinned_note))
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

    StaticSolution s;
    s.method = options.method;
    Eigen::VectorXd x;
    if (options.method == "cholmod")
      {
        Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>, Eigen::Lower> cholesky;
        cholesky.compute(K);
        if (cholesky.info() != Eigen::Success)
          throw std::runtime_error("static solve: the stiffness matrix is singular; the "
                                   "constraints leave a rigid-body motion (or a loose fragment) free");
        x = cholesky.solve(rhs);
      }
    else
      {
        K.makeCompressed();
        TrilinosReport report;
        const auto     solution = trilinos_solve(
          n_free, K.outerIndexPtr(), K.innerIndexPtr(), K.valuePtr(),
          std::vector<double>(rhs.data(), rhs.data() + n_free), options.method, options.tolerance,
          report);
        x          = Eigen::Map<const Eigen::VectorXd>(solution.data(), n_free);
        s.iterations = report.iterations;
      }

    s.free_dofs = n_free;
    s.note      = pinned_note;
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
