// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// Monitor "fragments": the bodies the specimen has broken into (cells joined by
// shared nodes or by an edge with an intact interface point, model::bodies),
// their count and the largest one's share of the mass per sample (on any rank
// count and either MPI model: dynamics::bodies_over_ranks); at the end
// each fragment's mass, area and equivalent diameter in fragments.csv and the
// mass-passing curve of the fragment sizes (the gradation of a fragmentation
// test, thesis Fig 2-10) in fragment_sizes.png. A fragment is a body that holds
// together, whether or not it has moved away.
#include <cfm/io/output.h>
#include <cfm/io/plot.h>
#include <cfm/dynamics/parallel.h>
#include <cfm/monitors/monitor.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <unordered_map>

namespace cfm::monitors
{
  namespace
  {
    class Fragments : public Monitor
    {
    public:
      explicit Fragments(const Setup &setup)
        : model(setup.model), thickness(setup.thickness),
          smallest(std::size_t(setup.number("Smallest fragment [cells]")))
      {}

      std::vector<std::string> columns() const override
      {
        return {"fragments", "largest_fragment_mass_fraction"};
      }

      void measure(const State &s, std::vector<double> &row) override
      {
        // Bodies change only when points break: recount then (collective: the
        // same count on every rank).
        if (!counted || s.measurements.broken != broken_seen)
          {
            broken_seen = s.measurements.broken;
            counted     = true;
            count(dynamics::bodies_over_ranks(model, s.solver.broken_points(), s.solver.ranks()),
                  s.solver.ranks());
            if (first_count == 0)
              first_count = fragments;
          }
        row.insert(row.end(), {double(fragments), largest_fraction});
      }

      void summarize(SummaryEntries &out) const override
      {
        io::JsonObject o;
        o.add("fragments", (long long)fragments)
          .add("bodies_at_start", (long long)first_count)
          .add("largest_fragment_mass_fraction", largest_fraction)
          .add("smallest_fragment_cells", (long long)smallest)
          .add("counted_fragments", (long long)counted_sizes.size())
          .add("median_diameter_m", median_diameter());
        out.emplace_back("fragments", o.str());
      }

      void plot(const std::string &directory) const override
      {
        std::ofstream f(directory + "/fragments.csv");
        f << "fragment,cells,mass_kg,area_m2,equivalent_diameter_m\n";
        f.precision(8);
        for (std::size_t i = 0; i < sizes.size(); ++i)
          f << i << ',' << sizes[i].cells << ',' << sizes[i].mass << ',' << sizes[i].area << ','
            << std::sqrt(4 * sizes[i].area / M_PI) << '\n';
        if (counted_sizes.size() < 2)
          return;
        // Mass passing (cumulative mass fraction of the fragments smaller than d).
        io::Curve passing{{}, {}, "mass passing [%]", {31, 119, 180}, true, true};
        double    sum = 0, mass = 0;
        for (const auto &z : counted_sizes)
          mass += z.mass;
        for (const auto &z : counted_sizes)
          {
            sum += z.mass;
            passing.x.push_back(std::sqrt(4 * z.area / M_PI) * 1e3);
            passing.y.push_back(100 * sum / mass);
          }
        io::write_plot(directory + "/fragment_sizes.png",
                       "Fragment sizes: " + std::to_string(counted_sizes.size()) +
                         " fragments of " + std::to_string(smallest) + "+ cells",
                       "equivalent diameter [mm]", "mass passing [%]", {passing});
      }

      void checkpoint(io::StateArchive &a) override
      {
        a.value("counted", counted);
        a.value("broken_seen", broken_seen);
        a.value("fragments", fragments);
        a.value("first_count", first_count);
        a.value("largest_fraction", largest_fraction);
        a.vector("sizes", sizes, io::StateArchive::root()); // (rank 0 writes them)
        a.vector("counted_sizes", counted_sizes, io::StateArchive::root());
      }

    private:
      struct Size
      {
        std::size_t cells = 0;
        double      mass = 0, area = 0;
      };

      void count(const dynamics::BodyLabels &b, const dynamics::Partition &ranks)
      {
        // This rank's share of each body (its owned cells; a replicated model's
        // rank 0 counts them all), by label, then every rank's summed on rank 0:
        // 4 numbers per body and rank it reaches.
        const std::size_t mine = model.partitioned ? model.owned_cells : ranks.rank == 0 ? model.n_cells : 0;
        std::unordered_map<unsigned, std::size_t> slot_of; // label -> its 4 numbers in shares
        std::vector<double>                        shares;
        for (std::size_t c = 0; c < mine; ++c)
          {
            const auto [it, added] = slot_of.emplace(b.of_cell[c], shares.size());
            if (added)
              shares.insert(shares.end(), {double(b.of_cell[c]), 0.0, 0.0, 0.0});
            double *z = &shares[it->second];
            z[1] += 1, z[2] += cell_mass(c), z[3] += model.cell_volume[c] / thickness;
          }
        if (total_mass == 0)
          {
            for (std::size_t c = 0; c < mine; ++c)
              total_mass += cell_mass(c);
            dynamics::sum_over_ranks(&total_mass, 1, ranks);
          }
        const auto all = dynamics::gather_to_root(shares, ranks);
        std::vector<std::pair<unsigned, Size>> merged; // (label, size), by label
        for (std::size_t k = 0; k + 3 < all.size(); k += 4)
          merged.push_back({unsigned(all[k]), Size{std::size_t(all[k + 1]), all[k + 2], all[k + 3]}});
        std::stable_sort(merged.begin(), merged.end(), // (a body's shares in rank order)
                         [](const auto &x, const auto &y) { return x.first < y.first; });
        sizes.clear();
        for (std::size_t i = 0; i < merged.size(); ++i)
          if (i > 0 && merged[i].first == merged[i - 1].first)
            {
              auto &z = sizes.back();
              z.cells += merged[i].second.cells, z.mass += merged[i].second.mass, z.area += merged[i].second.area;
            }
          else
            sizes.push_back(merged[i].second);
        // By mass; equal masses by cells, then area, so that the order is one.
        std::sort(sizes.begin(), sizes.end(), [](const Size &x, const Size &y) {
          return x.mass != y.mass ? x.mass < y.mass : x.cells != y.cells ? x.cells < y.cells : x.area < y.area;
        });
        fragments        = b.count;
        largest_fraction = sizes.empty() ? 0.0 : sizes.back().mass / total_mass;
        dynamics::broadcast_from_root(&largest_fraction, 1, ranks);
        counted_sizes.clear();
        for (const auto &z : sizes)
          if (z.cells >= smallest)
            counted_sizes.push_back(z);
      }

      double cell_mass(const std::size_t c) const
      {
        return model.cell_volume[c] * model.regions[model.cell_region[c]].material.density;
      }

      double median_diameter() const
      {
        // The diameter at 50 % mass passing, of the counted fragments.
        double mass = 0, sum = 0;
        for (const auto &z : counted_sizes)
          mass += z.mass;
        for (const auto &z : counted_sizes)
          if ((sum += z.mass) >= 0.5 * mass)
            return std::sqrt(4 * z.area / M_PI);
        return 0.0;
      }

      const model::Model &model;
      double              thickness;
      std::size_t         smallest;
      double              total_mass = 0; ///< of the whole model, at the first count
      bool                counted    = false;
      std::size_t         broken_seen = 0, fragments = 0, first_count = 0;
      double              largest_fraction = 0;
      std::vector<Size>   sizes, counted_sizes; ///< by mass, ascending
    };
  } // namespace
} // namespace cfm::monitors

CFM_REGISTER_MONITOR(fragments,
                     {"fragments",
                      "The bodies the specimen has broken into: count and the largest's mass "
                      "share per sample; fragments.csv (each one's mass, area, equivalent "
                      "diameter) and fragment_sizes.png (mass passing against size) at the end.",
                      false,
                      {{"Smallest fragment [cells]", "1", "integer",
                        "Fragments of fewer cells are left out of the size curve and the "
                        "median (single loose cells are the mesh's, not the rock's)."}},
                      [](const cfm::monitors::Setup &s) {
                        return std::make_unique<cfm::monitors::Fragments>(s);
                      }})
