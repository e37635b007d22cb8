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

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>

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

    /// The cell holding each point (a uniform grid of the cells' bounding boxes);
    /// -1 where none does. Of several (a point on an edge) the one it is deepest in.
    std::vector<long> locate(const model::Model &m, const std::vector<std::array<double, 2>> &pts)
    {
      std::vector<long> found(pts.size(), -1);
      if (pts.empty() || m.n_cells == 0)
        return found;
      double lo[2] = {1e300, 1e300}, hi[2] = {-1e300, -1e300};
      for (std::size_t i = 0; i < m.reference_position.size(); i += 2)
        for (int d = 0; d < 2; ++d)
          lo[d] = std::min(lo[d], m.reference_position[i + d]),
          hi[d] = std::max(hi[d], m.reference_position[i + d]);
      const std::size_t side = std::max<std::size_t>(1, std::size_t(std::sqrt(double(m.n_cells))));
      const double      span[2] = {std::max(hi[0] - lo[0], 1e-300), std::max(hi[1] - lo[1], 1e-300)};
      auto bin = [&](const double v, const int d) {
        return std::min(side - 1, std::size_t(std::max(0.0, (v - lo[d]) / span[d] * side)));
      };
      std::vector<std::vector<unsigned>> grid(side * side);
      for (std::size_t c = 0; c < m.n_cells; ++c)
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
        }
      return found;
    }
  } // namespace

  ProbeRecorder::ProbeRecorder(const model::Model &model, const std::vector<ProbeSpec> &specs,
                               const bool root_)
    : m(model), root(root_)
  {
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
            std::map<unsigned, std::vector<unsigned>> next; // vertex -> neighbours
            std::map<unsigned, unsigned>              node_of;
            for (std::size_t e = 0; e < it->edge_nodes.size() / 2; ++e)
              {
                const unsigned a = it->edge_nodes[2 * e], b = it->edge_nodes[2 * e + 1];
                const unsigned va = model.node_vertex[a], vb = model.node_vertex[b];
                next[va].push_back(vb), next[vb].push_back(va);
                node_of.emplace(va, a), node_of.emplace(vb, b);
              }
            std::map<unsigned, bool> done;
            auto walk = [&](unsigned v) {
              for (;;)
                {
                  done[v]          = true;
                  const unsigned n = node_of.at(v);
                  probe.spec.points.push_back(
                    {model.reference_position[2 * n], model.reference_position[2 * n + 1]});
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
          }
        const auto cells = locate(model, probe.spec.points);
        for (std::size_t p = 0; p < cells.size(); ++p)
          {
            const double x = probe.spec.points[p][0], y = probe.spec.points[p][1];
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
            a.vector(which + "values", snapshot->values);
          }
        std::uint64_t bytes = probe.file ? std::uint64_t(probe.file->tellp()) : 0;
        a.value("file_bytes", bytes);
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
