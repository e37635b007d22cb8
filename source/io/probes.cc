// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// Point probes (io/probes.h). A probe point is located once in a cell (its
// barycentric weights); at each step around a sample time the recorder takes
// the P1 interpolation of u and v and the cell's stress, and writes the sample
// by linear interpolation in time between the two steps that bracket it: u and
// stress hold at the step's time t, v at t - dt/2 (the central difference's half
// step), so each is interpolated on its own clock (error O(dt^2), below the
// scheme's). On several ranks each rank adds the part it owns (u, v: its nodes;
// stress: its cells) and the sample is their sum.
#include <cfm/dynamics/parallel.h>
#include <cfm/io/output.h>
#include <cfm/io/probes.h>
#include <cfm/io/scene.h>

#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <sstream>
#include <unordered_map>

namespace cfm::io
{
  namespace
  {
    constexpr unsigned per_point = 7; // ux, uy, vx, vy, sxx, syy, sxy

    /// Barycentric weights of (x, y) in cell c (reference configuration).
    std::array<double, 3> weights(const model::Model &m, const std::size_t c, const double x,
                                  const double y)
    {
      const unsigned *n = &m.cell_nodes[3 * c];
      const double   *a = &m.reference_position[2 * n[0]], *b = &m.reference_position[2 * n[1]],
                   *d = &m.reference_position[2 * n[2]];
      const double det = (b[0] - a[0]) * (d[1] - a[1]) - (d[0] - a[0]) * (b[1] - a[1]);
      const double w1  = ((x - a[0]) * (d[1] - a[1]) - (d[0] - a[0]) * (y - a[1])) / det;
      const double w2  = ((b[0] - a[0]) * (y - a[1]) - (x - a[0]) * (b[1] - a[1])) / det;
      return {1.0 - w1 - w2, w1, w2};
    }

    /// The cell holding each point among cells [0, searched) (a uniform grid of
    /// the cells' bounding boxes); -1 where none does. Of several (a point on an
    /// edge) the one it is deepest in (its smallest barycentric weight, into
    /// *depth if given), the first of equals.
    std::vector<long> locate(const model::Model &m, const std::vector<std::array<double, 2>> &pts,
                             const std::size_t searched, std::vector<double> *depth = nullptr)
    {
      std::vector<long> found(pts.size(), -1);
      if (depth)
        depth->assign(pts.size(), -std::numeric_limits<double>::infinity());
      if (pts.empty() || searched == 0)
        return found;
      double lo[2] = {1e300, 1e300}, hi[2] = {-1e300, -1e300};
      for (std::size_t i = 0; i < m.reference_position.size(); i += 2)
        for (int d = 0; d < 2; ++d)
          lo[d] = std::min(lo[d], m.reference_position[i + d]),
          hi[d] = std::max(hi[d], m.reference_position[i + d]);
      const std::size_t side = std::max<std::size_t>(1, std::size_t(std::sqrt(double(searched))));
      const double      span[2] = {std::max(hi[0] - lo[0], 1e-300), std::max(hi[1] - lo[1], 1e-300)};
      auto bin = [&](const double v, const int d) {
        return std::min(side - 1, std::size_t(std::max(0.0, (v - lo[d]) / span[d] * side)));
      };
      std::vector<std::vector<unsigned>> grid(side * side);
      for (std::size_t c = 0; c < searched; ++c)
        {
          double cl[2] = {1e300, 1e300}, ch[2] = {-1e300, -1e300};
          for (int j = 0; j < 3; ++j)
            for (int d = 0; d < 2; ++d)
              {
                const double v = m.reference_position[2 * m.cell_nodes[3 * c + j] + d];
                cl[d] = std::min(cl[d], v), ch[d] = std::max(ch[d], v);
              }
          for (std::size_t i = bin(cl[0], 0); i <= bin(ch[0], 0); ++i)
            for (std::size_t j = bin(cl[1], 1); j <= bin(ch[1], 1); ++j)
              grid[i * side + j].push_back(unsigned(c));
        }
      for (std::size_t p = 0; p < pts.size(); ++p)
        {
          const double x = pts[p][0], y = pts[p][1];
          if (x < lo[0] || x > hi[0] || y < lo[1] || y > hi[1])
            continue;
          double best = -1e-9; // a point on the outline, to round-off
          for (const unsigned c : grid[bin(x, 0) * side + bin(y, 1)])
            {
              const auto   w      = weights(m, c, x, y);
              const double inside = std::min({w[0], w[1], w[2]});
              if (inside > best)
                best = inside, found[p] = c;
            }
          if (depth && found[p] >= 0)
            (*depth)[p] = best;
        }
      return found;
    }

    /// Every rank's values, end to end in rank order, on every rank.
    std::vector<double> gather_over_ranks(const std::vector<double> &mine)
    {
      const MPI_Comm   comm  = dynamics::solver_communicator();
      const int        ranks = dynamics::mpi_size();
      const int        count = int(mine.size());
      std::vector<int> counts(static_cast<std::size_t>(ranks)), offsets(static_cast<std::size_t>(ranks) + 1, 0);
      MPI_Allgather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, comm);
      for (int r = 0; r < ranks; ++r)
        offsets[r + 1] = offsets[r] + counts[r];
      std::vector<double> all(static_cast<std::size_t>(offsets[ranks]));
      MPI_Allgatherv(mine.data(), count, MPI_DOUBLE, all.data(), counts.data(), offsets.data(),
                     MPI_DOUBLE, comm);
      return all;
    }

    constexpr long not_here = -2; ///< the point's cell is on other ranks only

    /// A per-rank model's locate: the cell of the whole mesh that one rank would
    /// choose (deepest; of equals the first in the whole model's order, which is
    /// its cells' Morton order), as this rank's local cell; not_here where this
    /// rank does not hold it, -1 where no rank does.
    std::vector<long> locate_over_ranks(const model::Model &m, const std::vector<std::array<double, 2>> &pts)
    {
      const MPI_Comm      comm = dynamics::solver_communicator();
      std::vector<double> depth, best;
      const auto          own = locate(m, pts, m.owned_cells, &depth);
      best = depth;
      MPI_Allreduce(MPI_IN_PLACE, best.data(), int(best.size()), MPI_DOUBLE, MPI_MAX, comm);
      std::vector<std::uint64_t> key(pts.size(), std::numeric_limits<std::uint64_t>::max());
      for (std::size_t p = 0; p < pts.size(); ++p)
        if (own[p] >= 0 && depth[p] == best[p])
          key[p] = m.cell_curve_key[std::size_t(own[p])];
      MPI_Allreduce(MPI_IN_PLACE, key.data(), int(key.size()), MPI_UINT64_T, MPI_MIN, comm);
      std::unordered_map<std::uint64_t, unsigned> cell_of_key;
      for (std::size_t c = 0; c < m.n_cells; ++c)
        cell_of_key.emplace(m.cell_curve_key[c], unsigned(c));
      std::vector<long> found(pts.size(), -1);
      for (std::size_t p = 0; p < pts.size(); ++p)
        if (std::isfinite(best[p]))
          {
            const auto it = cell_of_key.find(key[p]);
            found[p]       = it == cell_of_key.end() ? not_here : long(it->second);
          }
      return found;
    }
  } // namespace

  ProbeRecorder::ProbeRecorder(const model::Model &model, const std::vector<ProbeSpec> &specs,
                               const bool root_)
    : m(model), root(root_)
  {
    // A per-rank model on several ranks: every rank holding the chosen cell (its
    // owner, and the ranks with it in their ghost layer) adds the part it owns.
    const bool across_ranks = model.partitioned && dynamics::mpi_size() > 1;
    for (const auto &spec : specs)
      {
        Probe probe;
        probe.spec = spec;
        if (!spec.curve.empty())
          {
            // The curve's vertices in order along it: chain its edges by mesh vertex
            // (nodes of breakable cells are copies of one vertex), from an end.
            const auto it = std::find_if(model.boundaries.begin(), model.boundaries.end(),
                                         [&](const auto &b) { return b.name == spec.curve; });
            if (it == model.boundaries.end())
              throw InputError(spec.where + ", entry 'Curve': the mesh has no physical curve '" +
                               spec.curve + "'");
            // (A part holds its own cells' edges of the curve: the ranks put
            // theirs together, as (vertex, x, y) of both ends.)
            std::vector<double> ends;
            for (std::size_t e = 0; e < it->edge_nodes.size() / 2; ++e)
              for (int k = 0; k < 2; ++k)
                {
                  const unsigned n = it->edge_nodes[2 * e + k];
                  ends.insert(ends.end(), {double(model.node_vertex[n]), model.reference_position[2 * n],
                                           model.reference_position[2 * n + 1]});
                }
            if (across_ranks)
              ends = gather_over_ranks(ends);
            std::map<unsigned, std::vector<unsigned>>        next; // vertex -> neighbours
            std::map<unsigned, std::array<double, 2>>         position;
            for (std::size_t e = 0; e + 5 < ends.size(); e += 6)
              {
                const unsigned va = unsigned(ends[e]), vb = unsigned(ends[e + 3]);
                next[va].push_back(vb), next[vb].push_back(va);
                position.emplace(va, std::array<double, 2>{ends[e + 1], ends[e + 2]});
                position.emplace(vb, std::array<double, 2>{ends[e + 4], ends[e + 5]});
              }
            std::map<unsigned, bool> done;
            auto walk = [&](unsigned v) {
              for (;;)
                {
                  done[v] = true;
                  probe.spec.points.push_back(position.at(v));
                  const auto &nb = next[v];
                  const auto  to = std::find_if(nb.begin(), nb.end(),
                                                [&](const unsigned w) { return !done[w]; });
                  if (to == nb.end())
                    return;
                  v = *to;
                }
            };
            for (const auto &[v, nb] : next) // open pieces from their ends first
              if (nb.size() == 1 && !done[v])
                walk(v);
            for (const auto &[v, nb] : next) // then closed loops
              if (!done[v])
                walk(v);
            if (probe.spec.points.empty())
              throw InputError(spec.where + ", entry 'Curve': '" + spec.curve +
                               "' has no edge on the outer boundary (a curve probe samples the "
                               "vertices of an outer curve; for a curve inside the mesh, such as "
                               "an interface, list its points in 'Points')");
          }
        auto cells = across_ranks ? locate_over_ranks(model, probe.spec.points) :
                                    locate(model, probe.spec.points, model.n_cells);
        for (std::size_t p = 0; p < cells.size(); ++p)
          {
            const double x = probe.spec.points[p][0], y = probe.spec.points[p][1];
            if (cells[p] == not_here)
              {
                probe.points.push_back({x, y, no_cell, {0, 0, 0}});
                continue;
              }
            if (cells[p] < 0)
              {
                std::ostringstream msg;
                msg << spec.where << ", entry 'Points': (" << x << ", " << y
                    << ") m lies outside the mesh";
                throw InputError(msg.str());
              }
            const auto w = weights(model, std::size_t(cells[p]), x, y);
            probe.points.push_back({x, y, unsigned(cells[p]), {w[0], w[1], w[2]}});
          }
        if (!(spec.interval > 0))
          throw InputError(spec.where + ", entry 'Interval [s]': must be > 0");
        probes.push_back(std::move(probe));
      }
  }

  void ProbeRecorder::start(const dynamics::ExplicitSolver &solver, const std::string &directory)
  {
    for (auto &probe : probes)
      {
        const auto &spec = probe.spec;
        probe.file_name = directory + "/probe_" + spec.name + ".csv";
        if (root)
          {
            probe.file = std::make_unique<std::ofstream>(probe.file_name);
            if (!*probe.file)
              throw std::runtime_error("cannot write " + probe.file_name);
            *probe.file << "time_s,point,x_m,y_m";
            if (spec.displacement)
              *probe.file << ",ux_m,uy_m";
            if (spec.velocity)
              *probe.file << ",vx_m_s,vy_m_s";
            if (spec.stress)
              *probe.file << ",sxx_Pa,syy_Pa,sxy_Pa";
            *probe.file << '\n';
            probe.file->precision(15); // the exact sample times, to round-off
          }
      }
    // The state at t = 0: u(0), and v(0) (the first step is a half step).
    for (auto &probe : probes)
      {
        take(solver, probe, probe.current);
        probe.current.t_v = 0;
      }
    after_step(solver); // the sample at t = 0
  }

  ProbeRecorder::~ProbeRecorder() = default;

  void ProbeRecorder::take(const dynamics::ExplicitSolver &solver, Probe &probe,
                           Snapshot &into) const
  {
    const auto &part = solver.ranks();
    const auto &u = solver.displacement(), &v = solver.velocity();
    into.step = solver.steps_done();
    into.t_u  = solver.time();
    into.t_v  = solver.time() - 0.5 * solver.time_step();
    into.values.assign(per_point * probe.points.size(), 0.0);
    for (std::size_t p = 0; p < probe.points.size(); ++p)
      {
        const auto &pt  = probe.points[p];
        double     *out = &into.values[per_point * p];
        if (pt.cell == no_cell) // (not on this rank: its part is 0)
          continue;
        for (int j = 0; j < 3; ++j)
          {
            const unsigned n = m.cell_nodes[3 * pt.cell + j];
            if (!part.nodes.contains(n))
              continue;
            for (int d = 0; d < 2; ++d)
              out[d] += pt.w[j] * u[2 * n + d], out[2 + d] += pt.w[j] * v[2 * n + d];
          }
        if (probe.spec.stress && part.cells.contains(pt.cell))
          {
            double strain[3];
            solver.cell_state(pt.cell, strain, out + 4);
          }
      }
  }

  void ProbeRecorder::after_step(const dynamics::ExplicitSolver &solver)
  {
    const double dt = solver.time_step(), t = solver.time();
    for (auto &probe : probes)
      {
        // Take the state only at the steps around a sample: the one before it
        // (kept as `previous`) and the one that passes it.
        if (probe.next > t + 1.5 * dt)
          continue;
        if (probe.current.step != solver.steps_done())
          {
            std::swap(probe.previous, probe.current);
            take(solver, probe, probe.current);
          }
        const bool bracketed = probe.previous.step != std::size_t(-1) &&
                               probe.previous.step + 1 == probe.current.step;
        std::vector<double> rows;
        std::vector<double> times;
        while (probe.next <= t + 1e-12 * dt &&
               (bracketed || probe.next <= probe.current.t_u + 1e-12 * dt))
          {
            const Snapshot &a = bracketed ? probe.previous : probe.current, &b = probe.current;
            const double    su = b.t_u > a.t_u ? (probe.next - a.t_u) / (b.t_u - a.t_u) : 1.0;
            const double    sv = b.t_v > a.t_v ? (probe.next - a.t_v) / (b.t_v - a.t_v) : 1.0;
            for (std::size_t i = 0; i < b.values.size(); ++i)
              {
                const double s = (i % per_point) / 2 == 1 ? sv : su; // entries 2, 3: v
                rows.push_back(a.values[i] + s * (b.values[i] - a.values[i]));
              }
            times.push_back(probe.next);
            ++probe.samples;
            probe.next = probe.samples * probe.spec.interval;
          }
        if (rows.empty())
          continue;
        dynamics::sum_over_ranks(rows.data(), rows.size(), solver.ranks());
        if (!root)
          continue;
        auto &f = *probe.file;
        for (std::size_t k = 0; k < times.size(); ++k)
          for (std::size_t p = 0; p < probe.points.size(); ++p)
            {
              const double *r = &rows[(k * probe.points.size() + p) * per_point];
              f << times[k] << ',' << p << ',' << probe.points[p].x << ',' << probe.points[p].y;
              if (probe.spec.displacement)
                f << ',' << r[0] << ',' << r[1];
              if (probe.spec.velocity)
                f << ',' << r[2] << ',' << r[3];
              if (probe.spec.stress)
                f << ',' << r[4] << ',' << r[5] << ',' << r[6];
              f << '\n';
            }
        f.flush();
      }
  }

  void ProbeRecorder::checkpoint(StateArchive &a, const std::string &directory)
  {
    for (auto &probe : probes)
      {
        a.enter("probe/" + probe.spec.name);
        a.value("next", probe.next);
        a.value("samples", probe.samples);
        for (auto *snapshot : {&probe.previous, &probe.current})
          {
            const std::string which = snapshot == &probe.previous ? "previous/" : "current/";
            a.value(which + "step", snapshot->step);
            a.value(which + "t_u", snapshot->t_u);
            a.value(which + "t_v", snapshot->t_v);
            a.vector(which + "values", snapshot->values, StateArchive::sum()); // (this rank's nodes' share)
          }
        std::uint64_t bytes = probe.file ? std::uint64_t(probe.file->tellp()) : 0;
        a.value("file_bytes", bytes, StateArchive::root()); // (rank 0 writes it)
        a.leave();
        if (a.saving())
          continue;
        probe.file_name = directory + "/probe_" + probe.spec.name + ".csv";
        if (root)
          {
            probe.file = std::make_unique<std::ofstream>();
            continue_file(*probe.file, probe.file_name, bytes);
            probe.file->precision(15);
          }
      }
  }

  std::string ProbeRecorder::summary_json() const
  {
    JsonObject all;
    for (const auto &probe : probes)
      all.add_raw(probe.spec.name,
                  JsonObject()
                    .add("file", probe.file_name.substr(probe.file_name.rfind('/') + 1))
                    .add("points", (long long)probe.points.size())
                    .add("interval_s", probe.spec.interval)
                    .add("samples", (long long)probe.samples)
                    .str());
    return all.str();
  }
} // namespace cfm::io
