// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// Sparse direct solve (CHOLMOD supernodal Cholesky through Eigen). In 2-D a
// nested-dissection Cholesky of a million dofs takes seconds and needs no
// preconditioner tuning, whereas CG with algebraic multigrid struggles with the
// contrast k_t h/E ~ 1e3 between interface and bulk stiffness (doc/design.md).
#include <cfm/dynamics/parallel.h>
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

    /// An intact interface point's spring on [u_B - u_A]: a (k_t n n^T + k_s s s^T).
    void interface_spring(const model::Model &m, const std::size_t p, double k[2][2])
    {
      const auto   law = m.laws[m.point_law[p]]->properties();
      const double nx = m.point_normal[2 * p], ny = m.point_normal[2 * p + 1];
      const double a  = m.point_area[p];
      const double kt = law.normal_stiffness * a, ks = law.shear_stiffness * a;
      k[0][0] = kt * nx * nx + ks * ny * ny, k[0][1] = k[1][0] = (kt - ks) * nx * ny;
      k[1][1] = kt * ny * ny + ks * nx * nx;
    }

    /// K entry by entry into add(i, j, k) (local dofs): the cells [0, cells), each
    /// K_e = V B^T C B, and the intact interface points [0, points), each
    /// a (k_t n n^T + k_s s s^T) on [u_B - u_A].
    template <typename Add>
    void assemble_stiffness(const model::Model &m, const std::size_t cells, const std::size_t points, Add &&add)
    {
      double Ke[6][6];
      for (std::size_t c = 0; c < cells; ++c)
        {
          model::cell_stiffness(m, c, Ke);
          for (int r = 0; r < 6; ++r)
            for (int q = 0; q < 6; ++q)
              add(2 * m.cell_nodes[3 * c + r / 2] + r % 2, 2 * m.cell_nodes[3 * c + q / 2] + q % 2,
                  Ke[r][q]);
        }
      for (std::size_t p = 0; p < points; ++p)
        {
          if (m.initially_broken[p])
            continue;
          double k[2][2];
          interface_spring(m, p, k);
          const unsigned node[2] = {m.point_nodes[2 * p], m.point_nodes[2 * p + 1]};
          for (int s = 0; s < 2; ++s)
            for (int t = 0; t < 2; ++t)
              for (int i = 0; i < 2; ++i)
                for (int j = 0; j < 2; ++j)
                  add(2 * node[s] + i, 2 * node[t] + j, (s == t ? 1.0 : -1.0) * k[i][j]);
        }
    }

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

  namespace
  {
    /// pins_for_free_rigid_modes on a per-rank model (collective), for the model
    /// as one body: the bodies are the whole mesh's graph, which no rank holds, so
    /// a scene whose pre-cracked interfaces cut it into pieces gets its rigid
    /// modes pinned as a whole (a free piece then fails the solve). The rigid
    /// modes at the owned constrained dofs summed over the ranks; a free one is
    /// refused if the loads work on it, else pinned at the node nearest the
    /// centroid, then the farthest (ties by the node's key, so that every rank
    /// count pins the same node).
    void pin_free_rigid_modes_on_ranks(const model::Model &m, const std::vector<double> &load,
                                       std::vector<double> &fixed, const MPI_Comm comm,
                                       std::string &note)
    {
      double c[4] = {0, 0, double(m.owned_nodes), 0}; // centroid sums, count, size
      for (std::size_t n = 0; n < m.owned_nodes; ++n)
        c[0] += m.reference_position[2 * n], c[1] += m.reference_position[2 * n + 1];
      MPI_Allreduce(MPI_IN_PLACE, c, 3, MPI_DOUBLE, MPI_SUM, comm);
      const double cx = c[0] / std::max(c[2], 1.0), cy = c[1] / std::max(c[2], 1.0);
      for (std::size_t n = 0; n < m.owned_nodes; ++n)
        c[3] = std::max(c[3], std::hypot(m.reference_position[2 * n] - cx, m.reference_position[2 * n + 1] - cy));
      MPI_Allreduce(MPI_IN_PLACE, &c[3], 1, MPI_DOUBLE, MPI_MAX, comm);
      const double size = c[3] > 0 ? c[3] : 1.0;
      auto row = [&](const std::size_t d) {
        const std::size_t n = d / 2;
        const double xr = (m.reference_position[2 * n] - cx) / size, yr = (m.reference_position[2 * n + 1] - cy) / size;
        return d % 2 == 0 ? Eigen::Vector3d(1, 0, -yr) : Eigen::Vector3d(0, 1, xr);
      };
      Eigen::Matrix3d gram = Eigen::Matrix3d::Zero();
      Eigen::Vector3d work = Eigen::Vector3d::Zero(), work_scale = Eigen::Vector3d::Zero();
      for (std::size_t d = 0; d < 2 * m.owned_nodes; ++d)
        {
          const Eigen::Vector3d r = row(d);
          if (fixed[d])
            gram += r * r.transpose();
          else
            work += load[d] * r, work_scale += std::abs(load[d]) * r.cwiseAbs();
        }
      MPI_Allreduce(MPI_IN_PLACE, gram.data(), 9, MPI_DOUBLE, MPI_SUM, comm);
      MPI_Allreduce(MPI_IN_PLACE, work.data(), 3, MPI_DOUBLE, MPI_SUM, comm);
      MPI_Allreduce(MPI_IN_PLACE, work_scale.data(), 3, MPI_DOUBLE, MPI_SUM, comm);
      constexpr double rank_tolerance = 1e-9;
      auto rank_of = [&](const Eigen::Matrix3d &g) {
        Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> e(g);
        int r = 0;
        for (int k = 0; k < 3; ++k)
          r += e.eigenvalues()[k] > rank_tolerance * std::max(e.eigenvalues().maxCoeff(), 1.0);
        return r;
      };
      int rank = rank_of(gram);
      if (rank == 3)
        return;
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(gram);
      const double largest = std::max(eig.eigenvalues().maxCoeff(), 1.0);
      std::string  what;
      for (int k = 0; k < 3; ++k)
        if (eig.eigenvalues()[k] <= rank_tolerance * largest)
          {
            const Eigen::Vector3d mode = eig.eigenvectors().col(k);
            int                   axis = 0;
            mode.cwiseAbs().maxCoeff(&axis);
            what += (what.empty() ? "" : ", ") + std::string(mode_name[axis]);
            const double w = std::abs(mode.dot(work)), scale = mode.cwiseAbs().dot(work_scale);
            if (w > 1e-9 * scale && w > 0)
              throw std::runtime_error("static solve: the body can move freely (" +
                                       std::string(mode_name[axis]) +
                                       ": no prescribed displacement stops it) and its loads push "
                                       "it that way; there is no static equilibrium: prescribe a "
                                       "displacement there");
          }
      // The nearest and the farthest node: (distance, key) ordered over the ranks.
      auto pick = [&](const bool nearest) {
        struct
        {
          double        distance;
          std::uint64_t key;
          std::size_t   node;
        } best = {nearest ? 1e300 : -1.0, std::uint64_t(-1), std::size_t(-1)};
        for (std::size_t n = 0; n < m.owned_nodes; ++n)
          {
            const double r = std::hypot(m.reference_position[2 * n] - cx, m.reference_position[2 * n + 1] - cy);
            const bool better = nearest ? r < best.distance : r > best.distance;
            if (better || (r == best.distance && m.node_key[n] < best.key))
              best = {r, m.node_key[n], n};
          }
        double ranked[2] = {nearest ? best.distance : -best.distance, 0};
        double mine      = ranked[0];
        MPI_Allreduce(MPI_IN_PLACE, &ranked[0], 1, MPI_DOUBLE, MPI_MIN, comm);
        std::uint64_t key = mine == ranked[0] ? best.key : std::uint64_t(-1);
        MPI_Allreduce(MPI_IN_PLACE, &key, 1, MPI_UINT64_T, MPI_MIN, comm);
        return key == best.key && mine == ranked[0] ? best.node : std::size_t(-1);
      };
      const std::size_t near = pick(true), far = pick(false);
      for (const std::size_t node : {near, far})
        for (int d = 0; d < 2; ++d)
          {
            // Whether this dof raises the rank, decided where it is owned, agreed.
            double take = 0;
            Eigen::Vector3d r = Eigen::Vector3d::Zero();
            if (node != std::size_t(-1) && !fixed[2 * node + d])
              r = row(2 * node + d);
            MPI_Allreduce(MPI_IN_PLACE, r.data(), 3, MPI_DOUBLE, MPI_SUM, comm);
            if (rank < 3 && r.squaredNorm() > 0)
              {
                const Eigen::Matrix3d g2 = gram + r * r.transpose();
                if (const int r2 = rank_of(g2); r2 > rank)
                  gram = g2, rank = r2, take = 1;
              }
            if (take && node != std::size_t(-1))
              fixed[2 * node + d] = 1; // at 0 (value[] is 0 there)
          }
      note = "the body is free in " + what + " (its loads balance): the solution is defined up "
             "to that rigid motion, pinned at one node";
    }

    /// A per-rank model's static solve on the ranks (issue 11, item 6): each rank
    /// assembles its owned cells and owned interface points into the rows of the
    /// global dofs they touch (global node numbers: owned nodes contiguous per rank
    /// in rank order, ghosts' from their owners through the displacement exchange),
    /// Trilinos adds the entries for the neighbours' rows on their owners and
    /// solves. A constrained dof's row is the identity (scaled to the stiffness),
    /// its column moved to the right-hand side (the owner of the row that couples
    /// to it knows its value: constraints are exchanged like displacements).
    /// `load` must be complete on the owned nodes (ghost entries are not read).
    StaticSolution solve_on_ranks(const model::Model &m, const std::vector<double> &load,
                                  const std::vector<std::pair<unsigned, double>> &constraints,
                                  const StaticOptions &options)
    {
      const auto     start = std::chrono::steady_clock::now();
      const MPI_Comm comm  = solver_communicator();
      const auto     part  = make_rank_partition(m, mpi_rank(), mpi_size(), comm);
      unsigned long long owned = m.owned_nodes, first = 0, total = 0;
      MPI_Exscan(&owned, &first, 1, MPI_UNSIGNED_LONG_LONG, MPI_SUM, comm);
      if (mpi_rank() == 0)
        first = 0;
      MPI_Allreduce(&owned, &total, 1, MPI_UNSIGNED_LONG_LONG, MPI_SUM, comm);
      // Per local dof: its global number, whether it is prescribed, and to what
      // (the owners' values; the nodes past the ghosts belong to ghost cells only).
      const std::size_t   n_dofs = 2 * m.n_nodes;
      std::vector<double> global(n_dofs, -1), fixed(n_dofs, 0), value(n_dofs, 0);
      for (std::size_t d = 0; d < 2 * m.owned_nodes; ++d)
        global[d] = double(2 * first + d);
      for (const auto &[dof, v] : constraints)
        if (dof < 2 * m.owned_nodes)
          fixed[dof] = 1, value[dof] = v;
      std::string pinned_note;
      pin_free_rigid_modes_on_ranks(m, load, fixed, comm, pinned_note);
      part.displacement.run(global, false);
      part.displacement.run(fixed, false);
      part.displacement.run(value, false);

      // The stiffness scale of the identity rows: the largest cell diagonal.
      double Ke[6][6], scale = 0;
      for (std::size_t c = 0; c < m.owned_cells; ++c)
        {
          model::cell_stiffness(m, c, Ke);
          for (int r = 0; r < 6; ++r)
            scale = std::max(scale, Ke[r][r]);
        }
      MPI_Allreduce(MPI_IN_PLACE, &scale, 1, MPI_DOUBLE, MPI_MAX, comm);

      std::vector<unsigned long long> rows, columns;
      std::vector<double>             values;
      rows.reserve(36 * m.owned_cells + 16 * m.owned_points);
      columns.reserve(rows.capacity()), values.reserve(rows.capacity());
      std::vector<double> rhs(n_dofs, 0.0); // local: ghost rows' parts go to their owners
      for (std::size_t d = 0; d < 2 * m.owned_nodes; ++d)
        rhs[d] = fixed[d] ? scale * value[d] : load[d];
      auto add = [&](const unsigned i, const unsigned j, const double k) {
        if (global[i] < 0 || global[j] < 0)
          throw std::logic_error("static solve on ranks: a dof without a global number");
        if (fixed[i])
          return;
        if (fixed[j])
          {
            rhs[i] -= k * value[j];
            return;
          }
        rows.push_back((unsigned long long)global[i]);
        columns.push_back((unsigned long long)global[j]);
        values.push_back(k);
      };
      for (std::size_t d = 0; d < 2 * m.owned_nodes; ++d)
        if (fixed[d])
          rows.push_back((unsigned long long)global[d]), columns.push_back(rows.back()),
            values.push_back(scale);
      assemble_stiffness(m, m.owned_cells, m.owned_points, add);
      // The ghost rows' right-hand-side parts (from the fixed columns) to their owners.
      part.displacement.run(rhs, true);

      StaticSolution s;
      s.method = options.method == "cholmod" ? std::string("amesos-klu") : options.method;
      TrilinosReport report;
      const std::vector<double> b(rhs.begin(), rhs.begin() + std::ptrdiff_t(2 * m.owned_nodes));
      const auto x = trilinos_solve_distributed(comm, 2 * first, 2 * m.owned_nodes, 2 * total, rows,
                                                columns, values, b, s.method, options.tolerance,
                                                report, s.residual);
      s.iterations = report.iterations;
      unsigned long long counts[2] = {0, values.size()};
      for (std::size_t d = 0; d < 2 * m.owned_nodes; ++d)
        counts[0] += fixed[d] ? 0 : 1;
      MPI_Allreduce(MPI_IN_PLACE, counts, 2, MPI_UNSIGNED_LONG_LONG, MPI_SUM, comm);
      s.free_dofs = counts[0];
      s.nonzeros  = counts[1];
      s.note      = pinned_note;
      s.displacement.assign(n_dofs, 0.0);
      std::copy(x.begin(), x.end(), s.displacement.begin());
      part.displacement.run(s.displacement, false);
      s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      return s;
    }
  } // namespace

  StaticSolution solve_linear_static(const model::Model                            &m,
                                     const std::vector<double>                     &load,
                                     const std::vector<std::pair<unsigned, double>> &constraints,
                                     const StaticOptions                           &options)
  {
    if (m.partitioned && mpi_size() > 1)
      return solve_on_ranks(m, load, constraints, options);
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
    assemble_stiffness(m, m.n_cells, m.n_interface_points, add);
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
