// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
#include <cfm/io/output.h>
#include <cfm/scenes/reproduce.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>

namespace cfm::scenes
{
  double ReportRow::rel_diff() const
  {
    return std::abs(cfm - thesis) / std::max(std::abs(thesis), 1e-300);
  }

  bool ReportRow::pass() const { return tolerance < 0 || rel_diff() <= tolerance; }

  bool Report::all_pass() const
  {
    for (const auto &r : rows)
      if (!r.pass())
        return false;
    return true;
  }

  void Report::write(const std::string &dir) const
  {
    std::filesystem::create_directories(dir);
    std::string rows_json = "[";
    for (std::size_t i = 0; i < rows.size(); ++i)
      {
        const auto    &r = rows[i];
        io::JsonObject o;
        o.add("quantity", r.quantity)
          .add("thesis", r.thesis)
          .add("cfm", r.cfm)
          .add("rel_diff", r.rel_diff())
          .add("tolerance", r.tolerance < 0 ? std::numeric_limits<double>::quiet_NaN() : r.tolerance)
          .add_raw("pass", r.tolerance < 0 ? "null" : (r.pass() ? "true" : "false"))
          .add("note", r.note);
        rows_json += (i ? ",\n  " : "\n  ") + o.str();
      }
    rows_json += "\n]";
    std::string notes_json = "[";
    for (std::size_t i = 0; i < notes.size(); ++i)
      notes_json += (i ? ", " : "") + io::json_string(notes[i]);
    notes_json += "]";
    io::JsonObject report;
    report.add("case", case_name).add("title", title).add_raw("rows", rows_json).add_raw("notes", notes_json)
      .add_raw("all_pass", all_pass() ? "true" : "false");
    std::ofstream(dir + "/report.json") << report.str() << '\n';

    std::ofstream md(dir + "/report.md");
    md << "# " << case_name << ": " << title << "\n\n"
       << "| quantity | thesis | cfm | rel_diff | tolerance | pass | note |\n"
       << "| --- | --- | --- | --- | --- | --- | --- |\n";
    for (const auto &r : rows)
      {
        char buf[512], tol[32];
        std::snprintf(tol, sizeof tol, "%g", r.tolerance);
        std::snprintf(buf, sizeof buf, "| %s | %.5g | %.5g | %.3g | %s | %s | %s |\n",
                      r.quantity.c_str(), r.thesis, r.cfm, r.rel_diff(),
                      r.tolerance < 0 ? "—" : tol,
                      r.tolerance < 0 ? "reported" : (r.pass() ? "yes" : "**no**"), r.note.c_str());
        md << buf;
      }
    md << '\n';
    for (const auto &n : notes)
      md << "- " << n << '\n';
  }
} // namespace cfm::scenes
