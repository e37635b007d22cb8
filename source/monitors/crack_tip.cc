// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// Monitor "crack tip": where a running crack's tip is, how fast it runs and how
// the points along it failed (thesis chapter 8: Fig 8-5, 8-10, 8-11, Table 8-4).
//  - The tip: of the points whose damage has reached the threshold (1: failed),
//    the one furthest from the crack's start (the `Start` point, or the first
//    point that fails), its distance the crack length.
//  - The steady speed: the least-squares slope of the length over the `Speed
//    window`, by default the part of the run in which the length grows from 20 %
//    to 80 % of its final value (past the acceleration, before the far edge); its
//    scatter: the standard deviation of the slopes over the window's quarters.
//  - Per point: the time its damage first exceeded 0 and the time it failed (at the
//    monitor's sampling, the time series interval), written with its position,
//    distance and mode to crack_points.csv; energy dissipated per unit crack area.
// On any rank count and either MPI model: each rank follows its owned points, the
// tip and start are the lexicographically greatest candidates over the ranks, the
// fronts sum the failed edges' ends at vertices the ranks share, and the points'
// records come to rank 0 at the end (gather).
#include <cfm/dynamics/parallel.h>
#include <cfm/io/output.h>
#include <cfm/io/plot.h>
#include <cfm/monitors/monitor.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <unordered_map>

namespace cfm::monitors
{
  namespace
  {
    constexpr double unset = std::numeric_limits<double>::quiet_NaN();

    /// Least-squares slope of y(x) over samples i with x in [x0, x1].
    double slope(const std::vector<double> &x, const std::vector<double> &y, const double x0,
                 const double x1)
    {
      double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
      for (std::size_t i = 0; i < x.size(); ++i)
        if (x[i] >= x0 && x[i] <= x1)
          n += 1, sx += x[i], sy += y[i], sxx += x[i] * x[i], sxy += x[i] * y[i];
      const double d = n * sxx - sx * sx;
      return n >= 2 && d > 0 ? (n * sxy - sx * sy) / d : unset;
    }

    /// The lexicographically greatest (a, b, c) over the ranks, in place (three
    /// reductions; what one rank has on one).
    void greatest_over_ranks(double v[3], const dynamics::Partition &ranks)
    {
      constexpr double lowest = -std::numeric_limits<double>::infinity();
      double           a = v[0];
      dynamics::max_over_ranks(&a, 1, ranks);
      double b = v[0] == a ? v[1] : lowest;
      dynamics::max_over_ranks(&b, 1, ranks);
      double c = v[0] == a && v[1] == b ? v[2] : lowest;
      dynamics::max_over_ranks(&c, 1, ranks);
      v[0] = a, v[1] = b, v[2] = c;
    }

    /// (a, b, c) > (x, y, z), lexicographically.
    bool greater(const double a, const double b, const double c, const double *xyz)
    {
      return a != xyz[0] ? a > xyz[0] : b != xyz[1] ? b > xyz[1] : c > xyz[2];
    }

    class CrackTip : public Monitor
    {
    public:
      explicit CrackTip(const Setup &s) : model(s.model), thickness(s.thickness)
      {
        threshold = s.number("Damage threshold");
        if (!(threshold > 0 && threshold <= 1))
          s.fail("crack tip", "Damage threshold", "must be in (0, 1]");
        const auto start_text = s.text("Start [m]");
        if (!start_text.empty())
          {
            std::istringstream in(start_text);
            char               comma = 0;
            if (!(in >> start[0] >> comma >> start[1]) || comma != ',')
              s.fail("crack tip", "Start [m]", "'" + start_text + "' is not 'x, y'");
            has_start = true;
          }
        const auto window_text = s.text("Speed window [s]");
        if (!window_text.empty())
          {
            std::istringstream in(window_text);
            char               comma = 0;
            if (!(in >> window[0] >> comma >> window[1]) || comma != ',' || !(window[1] > window[0]))
              s.fail("crack tip", "Speed window [s]",
                     "'" + window_text + "' is not 't0, t1' with t1 > t0");
            fixed_window = true;
          }
        const std::size_t n = model.n_interface_points;
        first_damage.assign(n, unset);
        failure.assign(n, unset);
        mode.assign(n, 0);
        position.resize(2 * n);
        for (std::size_t p = 0; p < n; ++p)
          for (int d = 0; d < 2; ++d)
            position[2 * p + d] = 0.5 * (model.reference_position[2 * model.point_nodes[2 * p] + d] +
                                         model.reference_position[2 * model.point_nodes[2 * p + 1] + d]);
        // For the fronts: each point's mesh vertex (numbered here 0..), and which
        // vertices lie on the outline (on an edge of one cell only: right at every
        // vertex of a failed edge, whose cells around it any rank holding the
        // edge's points holds).
        const auto vertex_here = [&](const unsigned v) {
          const auto [it, added] = vertex_lookup.emplace(v, unsigned(vertex_id.size()));
          if (added)
            vertex_id.push_back(v);
          return it->second;
        };
        std::map<std::pair<unsigned, unsigned>, int> cells_on;
        for (std::size_t c = 0; c < model.n_cells; ++c)
          for (int j = 0; j < 3; ++j)
            {
              const unsigned a = vertex_here(model.node_vertex[model.cell_nodes[3 * c + j]]);
              const unsigned b = vertex_here(model.node_vertex[model.cell_nodes[3 * c + (j + 1) % 3]]);
              ++cells_on[{std::min(a, b), std::max(a, b)}];
            }
        on_outline.assign(vertex_id.size(), 0);
        for (const auto &[edge, count] : cells_on)
          if (count == 1)
            on_outline[edge.first] = on_outline[edge.second] = 1;
        edge_vertex.resize(n);
        for (std::size_t p = 0; p < n; ++p)
          edge_vertex[p] = vertex_of_node(model.point_nodes[2 * p]);
      }

      std::vector<std::string> columns() const override
      {
        return {"crack_tip_x_m", "crack_tip_y_m", "crack_length_m", "crack_speed_m_s",
                "crack_fronts"};
      }

      void measure(const State &s, std::vector<double> &row) override
      {
        const double t      = s.measurements.time;
        const auto   points = s.solver.owned_points();
        if (!started)
          {
            // Pre-cracked points are not the crack: they failed before the run.
            for (std::size_t p = points.begin; p < points.end; ++p)
              if (s.solver.history(p).broken)
                first_damage[p] = failure[p] = -1;
            started = true;
          }
        // The first failures (of this sample: the start, if none was given, is of
        // them the greatest in (x, y)), this rank's furthest failed point (of equal
        // distances the greatest in (x, y)), then both over the ranks.
        constexpr double lowest   = -std::numeric_limits<double>::infinity();
        double           first[3] = {lowest, lowest, lowest};
        for (std::size_t p = points.begin; p < points.end; ++p)
          {
            if (failure[p] == failure[p]) // failed before (or pre-cracked: -1)
              continue;
            const auto   h = s.solver.history(p);
            const double D = model.laws[model.point_law[p]]->damage(h);
            if (D > 0 && !(first_damage[p] == first_damage[p]))
              first_damage[p] = t;
            if (D >= threshold)
              {
                failure[p] = t, mode[p] = h.broken;
                if (!has_start && greater(0, position[2 * p], position[2 * p + 1], first))
                  first[0] = 0, first[1] = position[2 * p], first[2] = position[2 * p + 1];
              }
          }
        if (!has_start)
          {
            greatest_over_ranks(first, s.solver.ranks());
            if (first[0] == 0)
              start[0] = first[1], start[1] = first[2], has_start = true;
          }
        double tip[3] = {-1, 0, 0}; // distance, x, y
        if (has_start)
          for (std::size_t p = points.begin; p < points.end; ++p)
            if (failure[p] >= 0)
              {
                const double d = std::hypot(position[2 * p] - start[0], position[2 * p + 1] - start[1]);
                if (greater(d, position[2 * p], position[2 * p + 1], tip))
                  tip[0] = d, tip[1] = position[2 * p], tip[2] = position[2 * p + 1];
              }
        greatest_over_ranks(tip, s.solver.ranks());
        const double best = tip[0], where[2] = {tip[1], tip[2]};
        const double length = best > 0 ? best : 0.0;
        times.push_back(t);
        lengths.push_back(length);
        tip_x.push_back(best >= 0 ? where[0] : unset);
        tip_y.push_back(best >= 0 ? where[1] : unset);
        // Speed now: the slope over the last 5 samples.
        const std::size_t k = times.size();
        const double speed = k >= 5 ? slope(times, lengths, times[k - 5], times[k - 1]) : 0.0;
        speeds.push_back(speed);
        const auto [n_fronts, n_junctions] = fronts(s);
        most_fronts    = std::max(most_fronts, n_fronts);
        most_junctions = std::max(most_junctions, n_junctions);
        if (times.size() == 1)
          fronts_at_start = n_fronts, junctions_at_start = n_junctions;
        dissipated = s.measurements.interface_dissipated;
        row.insert(row.end(), {tip_x.back(), tip_y.back(), length, speed, double(n_fronts)});
      }

      void gather(const State &s) override
      {
        // Each rank's damaged points and outline vertices, to rank 0; records in
        // the order of failure, then of first damage, then of position, so that the
        // files are the same on any rank count.
        const auto          &ranks = s.solver.ranks();
        const auto           points = s.solver.owned_points();
        std::vector<double>  mine;
        for (std::size_t p = points.begin; p < points.end; ++p)
          if (failure[p] >= 0 || first_damage[p] >= 0)
            mine.insert(mine.end(), {position[2 * p], position[2 * p + 1], first_damage[p],
                                     failure[p] >= 0 ? failure[p] : -1.0, double(mode[p])});
        const auto all = dynamics::gather_to_root(mine, ranks);
        records.clear();
        for (std::size_t k = 0; k + 4 < all.size(); k += 5)
          records.push_back({all[k], all[k + 1], all[k + 2], all[k + 3], (unsigned char)all[k + 4]});
        const auto later = [](const double a, const double b) { // -1 (never) after every time
          return a < 0 || b < 0 ? a >= 0 && b < 0 : a < b;
        };
        std::sort(records.begin(), records.end(), [&](const Record &a, const Record &b) {
          if (a.failure != b.failure)
            return later(a.failure, b.failure);
          if (a.first_damage != b.first_damage)
            return later(a.first_damage, b.first_damage);
          return a.x != b.x ? a.x < b.x : a.y < b.y;
        });
        // The outline's vertices: the boundary nodes each rank owns (a replicated
        // model's rank 0: all).
        const std::size_t owned = model.partitioned ? model.owned_nodes : ranks.rank == 0 ? model.n_nodes : 0;
        mine.clear();
        for (const auto &b : model.boundaries)
          for (const unsigned node : b.nodes)
            if (node < owned)
              mine.insert(mine.end(), {model.reference_position[2 * node], model.reference_position[2 * node + 1]});
        const auto vertices = dynamics::gather_to_root(mine, ranks);
        outline.clear();
        for (std::size_t k = 0; k + 1 < vertices.size(); k += 2)
          outline.push_back({vertices[k], vertices[k + 1]});
      }

      void summarize(SummaryEntries &out) const override
      {
        io::JsonObject o;
        const double final_length = lengths.empty() ? 0 : lengths.back();
        const auto   steady       = steady_speed();
        std::size_t  failed = 0, in_tension = 0, in_shear = 0;
        double       first = unset, last = unset;
        for (const auto &r : records)
          if (r.failure >= 0)
            {
              ++failed;
              in_tension += r.mode == 1, in_shear += r.mode == 2;
              first = first == first ? std::min(first, r.failure) : r.failure;
              last  = last == last ? std::max(last, r.failure) : r.failure;
            }
        o.add("start_x_m", start[0])
          .add("start_y_m", start[1])
          .add("damage_threshold", threshold)
          .add("final_length_m", final_length)
          .add("points_failed", (long long)failed)
          .add("failed_in_tension", (long long)in_tension)
          .add("failed_in_shear", (long long)in_shear)
          .add("crack_fronts_at_start", (long long)fronts_at_start)
          .add("crack_fronts_max", (long long)most_fronts)
          .add("crack_junctions_at_start", (long long)junctions_at_start)
          .add("crack_junctions_max", (long long)most_junctions)
          .add_raw("branched", most_junctions > junctions_at_start ? "true" : "false")
          .add("first_failure_s", first == first ? first : -1.0)
          .add("last_failure_s", last == last ? last : -1.0)
          .add("steady_speed_m_s", steady.speed == steady.speed ? steady.speed : -1.0)
          .add("speed_scatter_m_s", steady.scatter == steady.scatter ? steady.scatter : -1.0)
          .add("speed_window_start_s", steady.t0)
          .add("speed_window_end_s", steady.t1)
          .add("dissipated_per_crack_area_J_m2",
               final_length > 0 ? dissipated / (final_length * thickness) : 0.0);
        out.emplace_back("crack", o.str());
      }

      void plot(const std::string &directory) const override
      {
        // Per point damaged in the run: where, when damaged, when failed and how,
        // in the order of failure (the points damaged only, after them).
        std::ofstream csv(directory + "/crack_points.csv");
        csv << "x_m,y_m,distance_m,first_damage_s,failure_s,mode\n";
        for (const auto &r : records)
          csv << r.x << ',' << r.y << ',' << std::hypot(r.x - start[0], r.y - start[1]) << ','
              << r.first_damage << ',' << r.failure << ','
              << (r.mode == 1 ? "tension" : r.mode == 2 ? "shear" : "") << '\n';
        if (times.empty())
          return;
        io::Curve length{{}, {}, "crack length [mm]", {31, 119, 180}};
        io::Curve speed{{}, {}, "speed [m/s] / 100", {214, 39, 40}};
        for (std::size_t i = 0; i < times.size(); ++i)
          {
            length.x.push_back(times[i] * 1e6), length.y.push_back(lengths[i] * 1e3);
            speed.x.push_back(times[i] * 1e6), speed.y.push_back(speeds[i] / 100);
          }
        const auto steady = steady_speed();
        char       title[160];
        std::snprintf(title, sizeof title, "Crack tip: steady speed %.0f +- %.0f m/s", steady.speed,
                      steady.scatter);
        io::write_plot(directory + "/crack_tip.png", title, "time [us]", "", {length, speed});

        // The crack path: the failed points coloured by when they failed (five
        // equal spans of the run's failures), over the outline's vertices.
        double t0 = 1e300, t1 = -1e300;
        for (const auto &r : records)
          if (r.failure >= 0)
            t0 = std::min(t0, r.failure), t1 = std::max(t1, r.failure);
        if (!(t1 >= t0))
          return;
        std::vector<io::Curve> path;
        io::Curve              edge{{}, {}, "outline", {170, 170, 170}, false, true};
        for (const auto &[x, y] : outline)
          edge.x.push_back(x * 1e3), edge.y.push_back(y * 1e3);
        path.push_back(std::move(edge));
        const std::array<std::uint8_t, 3> colours[5] = {
          {68, 1, 84}, {59, 82, 139}, {33, 145, 140}, {94, 201, 98}, {253, 231, 37}}; // viridis
        const double span = std::max(t1 - t0, 1e-300);
        for (int k = 0; k < 5; ++k)
          {
            char label[80];
            std::snprintf(label, sizeof label, "failed %.3g-%.3g us", (t0 + k * span / 5) * 1e6,
                          (t0 + (k + 1) * span / 5) * 1e6);
            path.push_back({{}, {}, label, colours[k], false, true});
          }
        for (const auto &r : records)
          if (r.failure >= 0)
            {
              auto &c = path[1 + std::min(4, int(5 * (r.failure - t0) / span))];
              c.x.push_back(r.x * 1e3), c.y.push_back(r.y * 1e3);
            }
        io::write_plot(directory + "/crack_times.png", "Crack path by failure time", "x [mm]",
                       "y [mm]", path);
      }

      void checkpoint(io::StateArchive &a) override
      {
        a.value("start", start);
        a.value("has_start", has_start);
        a.value("started", started);
        a.value("most_fronts", most_fronts);
        a.value("fronts_at_start", fronts_at_start);
        a.value("most_junctions", most_junctions);
        a.value("junctions_at_start", junctions_at_start);
        a.vector("first_damage", first_damage, io::StateArchive::per("point"));
        a.vector("failure", failure, io::StateArchive::per("point"));
        a.vector("mode", mode, io::StateArchive::per("point"));
        a.vector("times", times, io::StateArchive::same());
        a.vector("lengths", lengths, io::StateArchive::same());
        a.vector("tip_x", tip_x, io::StateArchive::same());
        a.vector("tip_y", tip_y, io::StateArchive::same());
        a.vector("speeds", speeds, io::StateArchive::same());
        a.value("dissipated", dissipated);
      }

    private:
      struct Record // a damaged point, for the files (rank 0, after gather)
      {
        double        x, y, first_damage, failure; ///< failure -1: not failed
        unsigned char mode;
      };
      std::vector<Record>                records;
      std::vector<std::array<double, 2>> outline; ///< rank 0, after gather
      /// The mesh vertices of this rank's cells, numbered here: mesh vertex ->
      /// here, and back; per vertex here whether it is on the outline and whether
      /// a cell at it is another rank's.
      std::unordered_map<unsigned, unsigned> vertex_lookup;
      std::vector<unsigned>              vertex_id;
      std::vector<unsigned char>         on_outline, shared_vertex;
      std::vector<unsigned>              edge_vertex; ///< per point: its vertex here
      std::size_t most_fronts = 0, fronts_at_start = 0, most_junctions = 0, junctions_at_start = 0;
      std::vector<unsigned> ends; ///< per vertex here (fronts' buffer)

      /// Crack fronts: interior mesh vertices where exactly one failed edge ends
      /// (an edge fails when both its points have; pre-cracked ones count): one
      /// running crack has one, a separate crack ahead of it two more. Junctions:
      /// interior vertices where three or more failed edges meet, i.e. where the
      /// crack forks (or a fragment breaks off): the branching count, since a crack
      /// confined to one line has fronts but never a junction. Collective over ranks.
      std::pair<std::size_t, std::size_t> fronts(const State &s)
      {
        const auto &ranks  = s.solver.ranks();
        const auto  points = s.solver.owned_points();
        ends.assign(vertex_id.size(), 0);
        double counts[2] = {0, 0}; // fronts, junctions
        if (!model.partitioned)
          {
            // A replicated model: an edge's two points may be two ranks' (their
            // owners go by the lower first cell of their nodes), so the failed
            // points per edge are summed over the ranks and every rank counts all.
            std::vector<double> failed_points(failure.size() / 2, 0.0);
            for (std::size_t p = points.begin; p < points.end; ++p)
              if (failure[p] == failure[p]) // failed (or pre-cracked: -1)
                failed_points[p / 2] += 1;
            dynamics::sum_over_ranks(failed_points.data(), failed_points.size(), ranks);
            for (std::size_t e = 0; e < failed_points.size(); ++e)
              if (failed_points[e] > 1.5)
                ++ends[edge_vertex[2 * e]], ++ends[edge_vertex[2 * e + 1]];
            for (std::size_t v = 0; v < ends.size(); ++v)
              if (!on_outline[v])
                counts[0] += ends[v] == 1, counts[1] += ends[v] >= 3;
            return {std::size_t(counts[0] + 0.5), std::size_t(counts[1] + 0.5)};
          }
        if (shared_vertex.empty()) // vertices of cells that are not this rank's
          {
            shared_vertex.assign(vertex_id.size(), 0);
            for (std::size_t c = model.owned_cells; c < model.n_cells; ++c)
              for (int j = 0; j < 3; ++j)
                shared_vertex[vertex_of_node(model.cell_nodes[3 * c + j])] = 1;
          }
        // A part: the failed edges of its points (both points of an edge are the
        // owner's of its side-A cell), their ends per vertex. All the edges at a
        // vertex of owned cells only are this rank's: counted here; at a vertex
        // of a ghost cell every rank's ends are summed first.
        for (std::size_t e = points.begin / 2; e < points.end / 2; ++e)
          if (failure[2 * e] == failure[2 * e] && failure[2 * e + 1] == failure[2 * e + 1])
            ++ends[edge_vertex[2 * e]], ++ends[edge_vertex[2 * e + 1]];
        std::vector<double> at_shared; // (vertex, ends, on outline)
        for (std::size_t v = 0; v < ends.size(); ++v)
          if (ends[v] > 0 && shared_vertex[v])
            at_shared.insert(at_shared.end(), {double(vertex_id[v]), double(ends[v]), double(on_outline[v])});
          else if (ends[v] > 0 && !on_outline[v])
            counts[0] += ends[v] == 1, counts[1] += ends[v] >= 3;
        dynamics::sum_over_ranks(counts, 2, ranks);
        const auto all = dynamics::gather_all(at_shared, ranks);
        std::map<unsigned, std::pair<unsigned, bool>> summed; // vertex -> (ends, on outline)
        for (std::size_t k = 0; k + 2 < all.size(); k += 3)
          {
            auto &z = summed[unsigned(all[k])];
            z.first += unsigned(all[k + 1]), z.second = z.second || all[k + 2] != 0;
          }
        for (const auto &[v, z] : summed)
          if (!z.second)
            counts[0] += z.first == 1, counts[1] += z.first >= 3;
        return {std::size_t(counts[0] + 0.5), std::size_t(counts[1] + 0.5)};
      }

      unsigned vertex_of_node(const unsigned node) const
      {
        return vertex_lookup.at(model.node_vertex[node]);
      }

      struct Steady
      {
        double speed = unset, scatter = unset, t0 = 0, t1 = 0;
      };

      Steady steady_speed() const
      {
        Steady r;
        if (times.size() < 4)
          return r;
        if (fixed_window)
          r.t0 = window[0], r.t1 = window[1];
        else
          {
            const double final_length = lengths.back();
            if (!(final_length > 0))
              return r;
            r.t0 = r.t1 = times.back();
            bool found = false;
            for (std::size_t i = 0; i < times.size(); ++i)
              {
                if (!found && lengths[i] >= 0.2 * final_length)
                  r.t0 = times[i], found = true;
                if (lengths[i] <= 0.8 * final_length)
                  r.t1 = times[i];
              }
          }
        r.speed = slope(times, lengths, r.t0, r.t1);
        // Scatter: the slopes over the window's four quarters.
        double sum = 0, sum2 = 0, n = 0;
        for (int q = 0; q < 4; ++q)
          {
            const double a = r.t0 + (r.t1 - r.t0) * q / 4, b = r.t0 + (r.t1 - r.t0) * (q + 1) / 4;
            const double v = slope(times, lengths, a, b);
            if (v == v)
              sum += v, sum2 += v * v, n += 1;
          }
        r.scatter = n >= 2 ? std::sqrt(std::max(0.0, (sum2 - sum * sum / n) / (n - 1))) : unset;
        return r;
      }

      const model::Model        &model;
      double                     thickness, threshold = 1;
      double                     start[2] = {0, 0}, window[2] = {0, 0};
      bool                       has_start = false, fixed_window = false, started = false;
      std::vector<double>        first_damage, failure, position;
      std::vector<unsigned char> mode;
      std::vector<double>        times, lengths, tip_x, tip_y, speeds;
      double                     dissipated = 0;
    };
  } // namespace
} // namespace cfm::monitors

CFM_REGISTER_MONITOR(
  crack_tip,
  {"crack tip",
   "A running crack's tip (the failed point furthest from its start), length and speed in "
   "time_series.csv; the steady speed and its scatter, failure counts and the energy "
   "dissipated per unit crack area in summary.json; crack_tip.png, and crack_points.csv with "
   "each point's first-damage and failure time.",
   false,
   {{"Start [m]", "", "anything",
     "Where the crack starts, 'x, y' [m] (e.g. the slit's tip); empty: the first point that "
     "fails."},
    {"Damage threshold", "1", "double",
     "A point is part of the crack once its damage reaches this, in (0, 1] (1: failed)."},
    {"Speed window [s]", "", "anything",
     "'t0, t1': the time window of the steady speed; empty: where the length grows from 20 % "
     "to 80 % of its final value."}},
   [](const cfm::monitors::Setup &s) { return std::make_unique<cfm::monitors::CrackTip>(s); }})
