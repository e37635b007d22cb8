// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// Monitor "law fields": the sums and largest values of the history fields the
// interface laws mark for it (laws::HistoryField::summary), per interface
// material: how often a rate law's multiplier hit its cap (the pole guard, spec
// §4), its largest damage, opening rate and rate-raised strength. In the default
// list: a run whose laws mark nothing adds no column and no summary entry.
#include <cfm/io/output.h>
#include <cfm/monitors/monitor.h>

namespace cfm::monitors
{
  namespace
  {
    class LawFields : public Monitor
    {
    public:
      explicit LawFields(const Setup &setup)
      {
        for (const auto &f : dynamics::law_field_summaries(setup.model))
          names.push_back(f.name);
      }

      std::vector<std::string> columns() const override { return names; }

      void measure(const State &s, std::vector<double> &row) override
      {
        values = s.measurements.law_field_summary;
        row.insert(row.end(), values.begin(), values.end());
      }

      void summarize(SummaryEntries &out) const override
      {
        if (names.empty())
          return;
        io::JsonObject o;
        for (std::size_t i = 0; i < names.size() && i < values.size(); ++i)
          o.add(names[i], values[i]);
        out.emplace_back("law_fields", o.str());
      }

      void checkpoint(io::StateArchive &a) override { a.vector("values", values, io::StateArchive::same()); }

    private:
      std::vector<std::string> names;
      std::vector<double>      values;
    };
  } // namespace
} // namespace cfm::monitors

CFM_REGISTER_MONITOR(law_fields,
                     {"law fields",
                      "Sums and largest values of the interface history fields the laws mark "
                      "(a rate law's capped steps, largest damage, opening rate, strength), per "
                      "interface material.",
                      true,
                      {},
                      [](const cfm::monitors::Setup &s) {
                        return std::make_unique<cfm::monitors::LawFields>(s);
                      }})
