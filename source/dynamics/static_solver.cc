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

#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <map>
#include <stdexcept>
#include <unordered_map>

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

    /// What one rank knows of one body, sent to the body's home rank (its label
    /// modulo the ranks), which decides for it. Labels are the body's lowest mesh
    /// triangle on any rank count.
    struct BodyBox
    {
      unsigned label;
      double   lo[2], hi[2];
    };
    /// A node that could carry a pin: (distance from the body's frame centre,
    /// key) ordered, the farthest's distance negated so that both are minima.
    struct Candidate
    {
      double        distance = 1e300;
      std::uint64_t key      = ~std::uint64_t(0);
      double        x = 0, y = 0;
      unsigned char fixed[2] = {1, 1};
      bool          before(const Candidate &o) const
      {
        return distance != o.distance ? distance < o.distance : key < o.key;
      }
    };
    struct BodyShare
    {
      unsigned  label;
      double    gram[9], work[3], work_scale[3];
      Candidate nearest, farthest;
    };
    struct BodyPin
    {
      unsigned      label;
      std::uint64_t key;
      unsigned char component;
    };
    /// A body left free: its frame centre, its free modes (bit per main axis) and
    /// the mode its loads push on (-1: none, they balance).
    struct BodyOutcome
    {
      unsigned      label;
      double        x, y;
      unsigned char free_modes;
      signed char   pushed;
    };

    constexpr unsigned no_body = unsigned(-1);

    int rank_of(const Eigen::Matrix3d &g)
    {
      constexpr double rank_tolerance = 1e-9;
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> e(g);
      int r = 0;
      for (int k = 0; k < 3; ++k)
        r += e.eigenvalues()[k] > rank_tolerance * std::max(e.eigenvalues().maxCoeff(), 1.0);
      return r;
    }

    std::string coordinates(const double x, const double y)
    {
      char text[64];
      std::snprintf(text, sizeof text, "(%.4g, %.4g) m", x, y);
      return text;
    }

    /// The rigid motions the constraints leave free, body by body (bodies: cells
    /// joined by shared nodes or intact interface points; on a per-rank model the
    /// whole mesh's, dynamics::bodies_over_ranks). A body's three rigid modes
    /// (x, y translation; rotation about its frame's centre, scaled by the frame)
    /// evaluated at its constrained dofs span a space of rank < 3 when some
    /// combination moves it without touching a constraint. K is then singular and
    /// the static problem has a solution only if the loads do no work on that
    /// motion (else: thrown, naming the body); when they do none, the solution is
    /// defined up to the motion, and one dof per free mode is pinned at 0 to pick
    /// one member of the family: of the node nearest the frame's centre, then of
    /// the farthest, taken while they raise the rank. The pinned dofs carry no
    /// reaction (the load is orthogonal to the motion), so the displacement field
    /// differs from any other solution only by a rigid motion. (R6's strip: held
    /// in y on two edges, free in x — a free x translation that CHOLMOD's
    /// round-off pivot made 'not positive definite' on one mesh in five.)
    ///
    /// On ranks each body's sums meet at its home rank. The frame is the body's
    /// bounding box (minima and maxima: the same numbers on any rank count, where
    /// a centroid's sum is not) and the candidates are ordered by (distance, node
    /// key), so every rank count pins the same nodes. `fixed` flags the
    /// constrained dofs (the owned ones are read); returns the local dofs to pin.
    /// Collective when `ranks` is given and parallel.
    std::vector<unsigned> pins_for_free_rigid_modes(const model::Model &m, const std::vector<double> &load,
                                                    const std::vector<unsigned char> &fixed,
                                                    const Partition *ranks, std::string &note)
    {
      const bool        spread = ranks && m.partitioned && ranks->parallel();
      const int         size   = spread ? ranks->size : 1;
      const std::size_t nodes  = m.partitioned ? m.owned_nodes : m.n_nodes;
      const auto triangle = [&](const std::size_t c) {
        return c < m.cell_mesh_index.size() ? m.cell_mesh_index[c] : unsigned(c);
      };
      const auto key_of = [&](const std::size_t n) {
        return n < m.node_key.size() ? m.node_key[n] : std::uint64_t(n);
      };
      std::vector<unsigned> label_of_cell(m.n_cells);
      if (spread)
        label_of_cell = bodies_over_ranks(m, m.initially_broken, *ranks).of_cell;
      else
        {
          const model::Bodies   b = model::bodies(m, m.initially_broken);
          std::vector<unsigned> lowest(b.count, no_body);
          for (std::size_t c = 0; c < m.n_cells; ++c)
            lowest[b.of_cell[c]] = std::min(lowest[b.of_cell[c]], triangle(c));
          for (std::size_t c = 0; c < m.n_cells; ++c)
            label_of_cell[c] = lowest[b.of_cell[c]];
        }
      // The bodies of this rank's nodes, in slots.
      std::unordered_map<unsigned, unsigned> slot_of;
      std::vector<unsigned>                  label_of_slot, slot_of_node(nodes, no_body);
      for (std::size_t c = 0; c < m.n_cells; ++c)
        for (int k = 0; k < 3; ++k)
          if (const unsigned n = m.cell_nodes[3 * c + k]; n < nodes && slot_of_node[n] == no_body)
            {
              const auto [it, added] = slot_of.emplace(label_of_cell[c], unsigned(label_of_slot.size()));
              if (added)
                label_of_slot.push_back(label_of_cell[c]);
              slot_of_node[n] = it->second;
            }
      const std::size_t slots = label_of_slot.size();
      const auto home = [&](const unsigned label) { return int(label % unsigned(size)); };

      // 1. The frames: this rank's boxes, merged at home (kept there), sent back.
      std::vector<BodyBox> box(slots);
      for (std::size_t s = 0; s < slots; ++s)
        box[s] = {label_of_slot[s], {1e300, 1e300}, {-1e300, -1e300}};
      for (std::size_t n = 0; n < nodes; ++n)
        if (const unsigned s = slot_of_node[n]; s != no_body)
          for (int d = 0; d < 2; ++d)
            box[s].lo[d] = std::min(box[s].lo[d], m.reference_position[2 * n + d]),
            box[s].hi[d] = std::max(box[s].hi[d], m.reference_position[2 * n + d]);
      std::unordered_map<unsigned, BodyBox> frame_at_home;
      {
        std::vector<std::vector<BodyBox>> out(size);
        for (const auto &b : box)
          out[home(b.label)].push_back(b);
        std::vector<int> from;
        const auto       in = exchange_records(out, &from);
        for (const auto &b : in)
          if (const auto [it, added] = frame_at_home.emplace(b.label, b); !added)
            for (int d = 0; d < 2; ++d)
              it->second.lo[d] = std::min(it->second.lo[d], b.lo[d]),
              it->second.hi[d] = std::max(it->second.hi[d], b.hi[d]);
        std::vector<std::vector<BodyBox>> back(size);
        for (std::size_t i = 0; i < in.size(); ++i)
          back[from[i]].push_back(frame_at_home.at(in[i].label));
        for (const auto &b : exchange_records(back))
          box[slot_of.at(b.label)] = b;
      }
      const auto centre = [](const BodyBox &b, const int d) { return 0.5 * (b.lo[d] + b.hi[d]); };
      // The rigid modes' values at a dof: x (1, 0, -y'), y (0, 1, x'), x' and y'
      // relative to the frame's centre over its half diagonal.
      const auto row = [&](const BodyBox &b, const double x, const double y, const int component) {
        const double half = 0.5 * std::hypot(b.hi[0] - b.lo[0], b.hi[1] - b.lo[1]);
        const double s = half > 0 ? half : 1.0, xr = (x - centre(b, 0)) / s, yr = (y - centre(b, 1)) / s;
        return component == 0 ? Eigen::Vector3d(1, 0, -yr) : Eigen::Vector3d(0, 1, xr);
      };

      // 2. The sums and the candidates, merged at home, which decides.
      std::vector<BodyShare>               share(slots);
      std::vector<std::array<unsigned, 2>> candidate_node(slots, {no_body, no_body});
      for (std::size_t s = 0; s < slots; ++s)
        share[s] = BodyShare{label_of_slot[s], {}, {}, {}, Candidate{}, Candidate{}};
      for (std::size_t n = 0; n < nodes; ++n)
        {
          const unsigned s = slot_of_node[n];
          if (s == no_body)
            continue;
          const double x = m.reference_position[2 * n], y = m.reference_position[2 * n + 1];
          auto        &z = share[s];
          Eigen::Map<Eigen::Matrix3d> gram(z.gram);
          Eigen::Map<Eigen::Vector3d> work(z.work), work_scale(z.work_scale);
          for (int d = 0; d < 2; ++d)
            {
              const Eigen::Vector3d r = row(box[s], x, y, d);
              if (fixed[2 * n + d])
                gram += r * r.transpose();
              else
                work += load[2 * n + d] * r, work_scale += std::abs(load[2 * n + d]) * r.cwiseAbs();
            }
          Candidate c{std::hypot(x - centre(box[s], 0), y - centre(box[s], 1)), key_of(n), x, y,
                      {fixed[2 * n], fixed[2 * n + 1]}};
          if (c.before(z.nearest))
            z.nearest = c, candidate_node[s][0] = unsigned(n);
          c.distance = -c.distance;
          if (c.before(z.farthest))
            z.farthest = c, candidate_node[s][1] = unsigned(n);
        }
      std::vector<BodyOutcome>          outcomes; // of the bodies at home here, by label
      std::vector<std::vector<BodyPin>> pins_out(size);
      {
        std::vector<std::vector<BodyShare>> out(size);
        for (const auto &z : share)
          out[home(z.label)].push_back(z);
        std::vector<int> from;
        const auto       in = exchange_records(out, &from);
        struct Merged
        {
          BodyShare sum;
          int       nearest_from, farthest_from;
        };
        std::map<unsigned, Merged> merged; // by label
        for (std::size_t i = 0; i < in.size(); ++i)
          {
            const auto &z = in[i];
            const auto [it, added] = merged.emplace(z.label, Merged{z, from[i], from[i]});
            if (added)
              continue;
            auto &sum = it->second.sum;
            for (int k = 0; k < 9; ++k)
              sum.gram[k] += z.gram[k];
            for (int k = 0; k < 3; ++k)
              sum.work[k] += z.work[k], sum.work_scale[k] += z.work_scale[k];
            if (z.nearest.before(sum.nearest))
              sum.nearest = z.nearest, it->second.nearest_from = from[i];
            if (z.farthest.before(sum.farthest))
              sum.farthest = z.farthest, it->second.farthest_from = from[i];
          }
        for (const auto &[label, body] : merged)
          {
            const BodyBox        &frame = frame_at_home.at(label);
            Eigen::Matrix3d       gram  = Eigen::Map<const Eigen::Matrix3d>(body.sum.gram);
            const Eigen::Vector3d work  = Eigen::Map<const Eigen::Vector3d>(body.sum.work),
                                  work_scale = Eigen::Map<const Eigen::Vector3d>(body.sum.work_scale);
            Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(gram);
            const double largest = std::max(eig.eigenvalues().maxCoeff(), 1.0);
            BodyOutcome  outcome{label, centre(frame, 0), centre(frame, 1), 0, -1};
            int          free_count = 0;
            for (int k = 0; k < 3; ++k)
              if (eig.eigenvalues()[k] <= 1e-9 * largest)
                {
                  const Eigen::Vector3d mode = eig.eigenvectors().col(k);
                  int                   axis = 0;
                  mode.cwiseAbs().maxCoeff(&axis);
                  outcome.free_modes |= (unsigned char)(1u << axis);
                  ++free_count;
                  const double w = std::abs(mode.dot(work)), scale = mode.cwiseAbs().dot(work_scale);
                  if (w > 1e-9 * scale && w > 0 && outcome.pushed < 0)
                    outcome.pushed = (signed char)axis;
                }
            if (free_count == 0)
              continue;
            outcomes.push_back(outcome);
            if (outcome.pushed >= 0)
              continue; // no equilibrium: thrown below, on every rank
            int rank = 3 - free_count;
            const std::pair<const Candidate *, int> candidates[2] = {
              {&body.sum.nearest, body.nearest_from}, {&body.sum.farthest, body.farthest_from}};
            for (const auto &[c, sender] : candidates)
              for (int d = 0; d < 2; ++d)
                {
                  if (rank == 3 || c->fixed[d])
                    continue;
                  const Eigen::Vector3d r  = row(frame, c->x, c->y, d);
                  const Eigen::Matrix3d g2 = gram + r * r.transpose();
                  if (const int r2 = rank_of(g2); r2 > rank)
                    gram = g2, rank = r2, pins_out[sender].push_back({label, c->key, (unsigned char)d});
                }
          }
      }

      // 3. The pins to the ranks that own their nodes.
      std::vector<unsigned> pinned;
      for (const auto &pin : exchange_records(pins_out))
        {
          const auto &node = candidate_node[slot_of.at(pin.label)];
          const unsigned n  = key_of(node[0]) == pin.key ? node[0] : node[1];
          pinned.push_back(2 * n + pin.component);
        }

      // 4. What was found, the same on every rank: the free bodies of lowest
      // labels, the lowest one that cannot be in equilibrium first.
      constexpr std::size_t shown = 5;
      std::vector<BodyOutcome> told;
      for (const auto &o : outcomes)
        if (o.pushed >= 0)
          {
            told.push_back(o);
            break;
          }
      for (std::size_t i = 0; i < outcomes.size() && i < shown; ++i)
        told.push_back(outcomes[i]);
      double free_bodies = double(outcomes.size());
      if (spread)
        {
          sum_over_ranks(&free_bodies, 1, *ranks);
          told = exchange_records(std::vector<std::vector<BodyOutcome>>(size, told));
        }
      std::sort(told.begin(), told.end(), [](const BodyOutcome &a, const BodyOutcome &b) { return a.label < b.label; });
      told.erase(std::unique(told.begin(), told.end(),
                             [](const BodyOutcome &a, const BodyOutcome &b) { return a.label == b.label; }),
                 told.end());
      for (const auto &o : told)
        if (o.pushed >= 0)
          throw std::runtime_error("static solve: the body of cells near " + coordinates(o.x, o.y) +
                                   " can move freely (" + mode_name[o.pushed] +
                                   ": no prescribed displacement stops it) and its loads push it "
                                   "that way; there is no static equilibrium: prescribe a "
                                   "displacement there");
      for (std::size_t i = 0; i < told.size() && i < shown; ++i)
        {
          std::string what;
          for (int axis = 0; axis < 3; ++axis)
            if (told[i].free_modes & (1u << axis))
              what += (what.empty() ? "" : ", ") + std::string(mode_name[axis]);
          note += (note.empty() ? "" : "; ") + std::string("the body near ") +
                  coordinates(told[i].x, told[i].y) + " is free in " + what +
                  " (its loads balance): the solution is defined up to that rigid motion, pinned "
                  "at one node";
        }
      if (const auto more = std::size_t(free_bodies + 0.5); more > shown)
        note += "; and " + std::to_string(more - shown) + " more bodies free the same way";
      return pinned;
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
      {
        const std::vector<unsigned char> held(fixed.begin(), fixed.end());
        for (const unsigned dof : pins_for_free_rigid_modes(m, load, held, &part, pinned_note))
          fixed[dof] = 1; // at 0 (value[] is 0 there)
      }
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
      s.method = options.method == "cholmod" ? std::string("amesos-mumps") : options.method;
      TrilinosReport report;
      const std::vector<double> b(rhs.begin(), rhs.begin() + std::ptrdiff_t(2 * m.owned_nodes));
      const auto x = trilinos_solve_distributed(comm, 2 * first, 2 * m.owned_nodes, 2 * total, rows,
                                                columns, values, b, s.method, options.tolerance,
                                                report, s.residual);
      s.iterations = report.iterations;
      unsigned long long free_dofs = 0;
      for (std::size_t d = 0; d < 2 * m.owned_nodes; ++d)
        free_dofs += fixed[d] ? 0 : 1;
      MPI_Allreduce(MPI_IN_PLACE, &free_dofs, 1, MPI_UNSIGNED_LONG_LONG, MPI_SUM, comm);
      s.free_dofs = free_dofs;
      // (The constrained dofs' identity rows are in the matrix too.)
      s.nonzeros = report.nonzeros;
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
    {
      std::vector<unsigned char> held(n_dofs);
      for (std::size_t d = 0; d < n_dofs; ++d)
        held[d] = free_index[d] < 0;
      for (const unsigned dof : pins_for_free_rigid_modes(m, load, held, nullptr, pinned_note))
        free_index[dof] = -1, prescribed[dof] = 0.0;
    }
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
    s.nonzeros  = 2 * std::size_t(K.nonZeros()) - std::size_t(n_free); // both triangles, as on ranks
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
