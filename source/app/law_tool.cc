// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// `cfm law SCENE.prm --path PATH.csv [--interface A-B] [--steps N] [--output DIR]`:
// one point of an interface law of the scene (any registered law, with the
// scene's entries) driven along an opening/slip path in time, so that a user sees
// what the law does before running it: tractions, damage, dissipated and stored
// energy per step in law_path.csv, the traction-opening (and -slip) curves in
// law_path.png, totals on the terminal. The path file has a header naming the
// columns time_s, opening_m and slip_m (any order; slip_m optional); between two
// rows the jump moves linearly in --steps steps (default 200). A rate law reads
// the opening rate from the times; rows with equal times are a static path.
#include <cfm/io/plot.h>
#include <cfm/io/scene.h>
#include <cfm/laws/law.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

namespace cfm::app
{
  namespace
  {
    struct Row
    {
      double t, dn, ds;
    };

    std::vector<Row> read_path(const std::string &file)
    {
      std::ifstream in(file);
      if (!in)
        throw std::runtime_error("cannot open the path file '" + file + "'");
      std::string line;
      if (!std::getline(in, line))
        throw std::runtime_error("'" + file + "' is empty; it needs a header 'time_s,opening_m,slip_m'");
      std::vector<std::string> names;
      {
        std::stringstream header(line);
        std::string       name;
        while (std::getline(header, name, ','))
          {
            name.erase(0, name.find_first_not_of(" \t\r"));
            name.erase(name.find_last_not_of(" \t\r") + 1);
            names.push_back(name);
          }
      }
      auto column = [&](const std::string &name) {
        const auto it = std::find(names.begin(), names.end(), name);
        return it == names.end() ? -1 : int(it - names.begin());
      };
      const int ct = column("time_s"), cn = column("opening_m"), cs = column("slip_m");
      if (ct < 0 || cn < 0)
        throw std::runtime_error("'" + file + "', header: needs the columns time_s and opening_m "
                                 "(and optionally slip_m); it has '" + line + "'");
      std::vector<Row> rows;
      for (int number = 2; std::getline(in, line); ++number)
        {
          if (line.find_first_not_of(" \t\r") == std::string::npos)
            continue;
          std::stringstream        fields(line);
          std::string              field;
          std::vector<double>      values;
          while (std::getline(fields, field, ','))
            {
              std::size_t used = 0;
              double      v    = 0;
              try
                {
                  v = std::stod(field, &used);
                }
              catch (const std::exception &)
                {
                  used = 0;
                }
              if (used == 0)
                throw std::runtime_error("'" + file + "', line " + std::to_string(number) +
                                         ": '" + field + "' is not a number");
              values.push_back(v);
            }
          if (int(values.size()) != int(names.size()))
            throw std::runtime_error("'" + file + "', line " + std::to_string(number) + ": " +
                                     std::to_string(values.size()) + " values for " +
                                     std::to_string(names.size()) + " columns");
          rows.push_back({values[ct], values[cn], cs >= 0 ? values[cs] : 0.0});
          if (rows.size() > 1 && rows.back().t < rows[rows.size() - 2].t)
            throw std::runtime_error("'" + file + "', line " + std::to_string(number) +
                                     ": time_s goes back");
        }
      if (rows.empty())
        throw std::runtime_error("'" + file + "' has no rows after its header");
      return rows;
    }
  } // namespace

  int law_tool(const std::vector<std::string> &args)
  {
    std::string scene_file, path_file, interface_name, output = "output/law";
    unsigned    steps = 200;
    for (std::size_t i = 1; i < args.size(); ++i)
      {
        const auto &a   = args[i];
        const bool  has = i + 1 < args.size();
        if (a == "--path" && has)
          path_file = args[++i];
        else if (a == "--interface" && has)
          interface_name = args[++i];
        else if (a == "--output" && has)
          output = args[++i];
        else if (a == "--steps" && has)
          steps = unsigned(std::max(1L, std::atol(args[++i].c_str())));
        else if (scene_file.empty() && a.rfind("--", 0) != 0)
          scene_file = a;
        else
          {
            std::cerr << "usage: cfm law SCENE.prm --path PATH.csv [--interface A-B] [--steps N] "
                         "[--output DIR]\n";
            return 2;
          }
      }
    if (scene_file.empty() || path_file.empty())
      {
        std::cerr << "usage: cfm law SCENE.prm --path PATH.csv [--interface A-B] [--steps N] "
                     "[--output DIR]\n";
        return 2;
      }
    try
      {
        const auto  scene = io::read_scene(scene_file, output);
        const auto &list  = scene.model.interface_materials;
        if (list.empty())
          throw std::runtime_error("'" + scene_file + "' has no Interface subsection");
        const model::InterfaceMaterialSpec *chosen = nullptr;
        std::string                         names;
        for (const auto &m : list)
          {
            const std::string name = m.region_a + "-" + m.region_b;
            names += (names.empty() ? "" : ", ") + name;
            if (interface_name.empty() || name == interface_name ||
                m.region_b + "-" + m.region_a == interface_name)
              chosen = chosen ? chosen : &m;
          }
        if (!chosen)
          throw std::runtime_error("'" + scene_file + "' has no 'Interface " + interface_name +
                                   "' (it has: " + names + ")");
        if (interface_name.empty() && list.size() > 1)
          std::cerr << "cfm law: the scene has several interfaces (" << names << "); using "
                    << chosen->region_a << "-" << chosen->region_b << " (--interface picks one)\n";
        const laws::Law &law  = *chosen->law;
        const auto       rows = read_path(path_file);

        std::filesystem::create_directories(output);
        std::ofstream csv(output + "/law_path.csv");
        csv << "time_s,opening_m,slip_m,normal_traction_Pa,shear_traction_Pa,damage,"
               "dissipated_J_m2,stored_J_m2,broken\n";
        char                line[512];
        laws::PointHistory  h = law.initial(false);
        io::Curve           normal{{}, {}, "T_n vs opening", {31, 119, 180}};
        io::Curve           shear{{}, {}, "T_s vs slip", {214, 39, 40}};
        double              peak_n = 0, peak_s = 0, work = 0;
        laws::Traction      previous{0, 0};
        double              pn = rows.front().dn, ps = rows.front().ds, pt = rows.front().t;
        auto                emit = [&](const double t, const double dn, const double ds) {
          const double         dt = t - pt;
          const laws::Traction tr = law.evaluate(dn, ds, dt, h);
          work += 0.5 * ((previous.normal + tr.normal) * (dn - pn) + (previous.shear + tr.shear) * (ds - ps));
          previous = tr, pn = dn, ps = ds, pt = t;
          peak_n   = std::max(peak_n, tr.normal);
          peak_s   = std::max(peak_s, std::abs(tr.shear));
          std::snprintf(line, sizeof line, "%.9e,%.9e,%.9e,%.9e,%.9e,%.9f,%.9e,%.9e,%d\n", t, dn,
                        ds, tr.normal, tr.shear, law.damage(h), h.dissipated,
                        law.stored_energy(dn, ds, h), int(h.broken));
          csv << line;
          normal.x.push_back(dn * 1e6), normal.y.push_back(tr.normal * 1e-6);
          shear.x.push_back(ds * 1e6), shear.y.push_back(tr.shear * 1e-6);
        };
        emit(rows.front().t, rows.front().dn, rows.front().ds);
        for (std::size_t r = 1; r < rows.size(); ++r)
          for (unsigned k = 1; k <= steps; ++k)
            {
              const double f = double(k) / steps;
              emit(rows[r - 1].t + f * (rows[r].t - rows[r - 1].t),
                   rows[r - 1].dn + f * (rows[r].dn - rows[r - 1].dn),
                   rows[r - 1].ds + f * (rows[r].ds - rows[r - 1].ds));
            }
        std::vector<io::Curve> curves{normal};
        if (peak_s > 0)
          curves.push_back(shear);
        io::write_plot(output + "/law_path.png",
                       "Law = " + law.name() + " (" + chosen->region_a + "-" + chosen->region_b + ")",
                       "opening / slip [um]", "traction [MPa]", curves);
        const double stored = law.stored_energy(pn, ps, h);
        std::printf("cfm law: Law = %s of 'Interface %s-%s' along %s (%zu rows x %u steps)%s\n"
                    "  peak normal traction %.4g MPa, peak |shear traction| %.4g MPa\n"
                    "  final damage %.4f%s; dissipated %.6g J/m^2 (static fracture energy "
                    "%.6g), stored %.6g J/m^2\n"
                    "  work of the tractions %.6g J/m^2 (trapezoid); stored + dissipated %s by "
                    "%.2e of it (the trapezoid's error at kinks: more --steps lower it)\n"
                    "  %s/law_path.csv, %s/law_path.png\n",
                    law.name().c_str(), chosen->region_a.c_str(), chosen->region_b.c_str(),
                    path_file.c_str(), rows.size(), steps,
                    law.rate_dependent() ? " (rate-dependent: the times matter)" : "",
                    peak_n * 1e-6, peak_s * 1e-6, law.damage(h),
                    h.broken == 1 ? ", failed in tension" : h.broken == 2 ? ", failed in shear" : "",
                    h.dissipated, law.fracture_energy(), stored, work,
                    std::abs(work - stored - h.dissipated) <= 1e-6 * std::max(std::abs(work), 1e-300) ?
                      "agree" : "differ",
                    std::abs(work - stored - h.dissipated) / std::max(std::abs(work), 1e-300),
                    output.c_str(), output.c_str());
        std::printf("  history at the end:");
        const auto &fields = law.history_fields();
        for (std::size_t k = 0; k < fields.size(); ++k)
          std::printf(" %s = %.6g %s;", fields[k].name.c_str(), h.field[k], fields[k].unit.c_str());
        std::printf("\n");
        if (!law.energy_caveat().empty())
          std::printf("  note: %s\n", law.energy_caveat().c_str());
        if (law.rate_time() < 0)
          std::printf("  note: 'Opening rate relaxation time = auto' is chosen by a run from its "
                      "time step; this path used each of its own steps' rates (tau = 0): set a "
                      "time to drive the law a run uses (the run prints it)\n");
        return 0;
      }
    catch (const std::exception &e)
      {
        std::cerr << "cfm: error: " << e.what() << '\n';
        return 1;
      }
  }
} // namespace cfm::app
