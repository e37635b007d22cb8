// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
#include <cfm/io/checks.h>
#include <cfm/io/output.h>
#include <cfm/laws/cfm_law.h>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <optional>
#include <sstream>
#include <tuple>

namespace cfm::io
{
  namespace
  {
    std::string number(const double x, const int digits = 4)
    {
      std::ostringstream s;
      s.precision(digits);
      s << x;
      return s.str();
    }

    std::string bytes_text(const double bytes)
    {
      return bytes >= 1e9 ? number(bytes / 1e9, 3) + " GB" :
             bytes >= 1e6 ? number(bytes / 1e6, 3) + " MB" :
                            number(bytes / 1e3, 3) + " kB";
    }

    std::string file_kind(const std::filesystem::file_status &status)
    {
      using std::filesystem::file_type;
      switch (status.type())
        {
          case file_type::regular:
            return "a regular file";
          case file_type::character:
            return "a character device";
          case file_type::block:
            return "a block device";
          case file_type::fifo:
            return "a pipe";
          case file_type::socket:
            return "a socket";
          default:
            return "not a directory";
        }
    }

    std::string length_unit_name(const double unit)
    {
      return unit == 1 ? "m" : unit == 1e-2 ? "cm" : unit == 1e-3 ? "mm" : "um";
    }
  } // namespace

  void check_output_directory(const std::string &directory, const std::string &given_by)
  {
    namespace fs = std::filesystem;
    const std::string where = given_by + ": the output directory '" + directory + "'";
    // (given_by: "'scene.prm', --output" or "'scene.prm', subsection 'Output', entry 'Directory'")
    if (directory.empty())
      throw InputError(where + " is empty");
    std::error_code ec;
    const fs::path  path   = fs::absolute(directory, ec);
    const auto      status = fs::status(path, ec);
    const std::string probe_name = ".cfm-write-probe-" + std::to_string(::getpid());
    if (fs::exists(status))
      {
        if (!fs::is_directory(status))
          throw InputError(where + " is " + file_kind(status) +
                           ", not a directory; give a folder (it is created if missing)");
        const fs::path probe = path / probe_name;
        const int      fd    = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL, 0600);
        if (fd < 0)
          throw InputError(where + " cannot be written (" + std::strerror(errno) + ")");
        ::close(fd);
        ::unlink(probe.c_str());
        return;
      }
    // Missing: the nearest existing ancestor must take a new folder.
    fs::path ancestor = path.parent_path();
    while (!fs::exists(ancestor, ec) && ancestor != ancestor.parent_path())
      ancestor = ancestor.parent_path();
    const auto ancestor_status = fs::status(ancestor, ec);
    if (!fs::is_directory(ancestor_status))
      throw InputError(where + " cannot be created: '" + ancestor.string() + "' is " +
                       file_kind(ancestor_status) + ", not a directory");
    const fs::path probe = ancestor / probe_name;
    if (::mkdir(probe.c_str(), 0700) != 0)
      throw InputError(where + " cannot be created: '" + ancestor.string() +
                       "' does not take a new folder (" + std::strerror(errno) + ")");
    ::rmdir(probe.c_str());
  }

  void check_expressions(const model::Model &model, const dynamics::SolverSettings &settings,
                         const double length_unit)
  {
    const std::string unit = length_unit_name(length_unit);
    auto check = [&](const dynamics::Expression &e, const double x, const double y) {
      const double value = e(x, y, 0.0);
      if (std::isfinite(value))
        return;
      std::string at = "t = 0 s";
      if (!e.uniform_in_space())
        at += ", x = " + number(x, 6) + " m, y = " + number(y, 6) + " m" +
              (unit == "m" ? "" : " (" + number(x / length_unit, 6) + ", " +
                                    number(y / length_unit, 6) + " " + unit + ")");
      throw InputError(e.entry() + ": '" + e.text() + "' is " +
                       (std::isnan(value) ? "NaN" : "infinite") + " at " + at +
                       ", where it is first used; a prescribed value must be finite wherever "
                       "and whenever it applies (x, y in m, t in s)");
    };
    // Every node, or once for an expression of t alone.
    auto check_at_nodes = [&](const dynamics::Expression &e, const std::vector<unsigned> *nodes) {
      const std::size_t n = nodes ? nodes->size() : model.n_nodes;
      for (std::size_t i = 0; i < n; ++i)
        {
          const unsigned node = nodes ? (*nodes)[i] : unsigned(i);
          check(e, model.reference_position[2 * node], model.reference_position[2 * node + 1]);
          if (e.uniform_in_space())
            return;
        }
    };
    for (const auto &v : settings.initial_velocity)
      if (v)
        check_at_nodes(*v, nullptr);
    for (const auto &bc : settings.boundary_conditions)
      {
        const auto b = std::find_if(model.boundaries.begin(), model.boundaries.end(),
                                    [&](const auto &x) { return x.name == bc.boundary; });
        if (b == model.boundaries.end())
          continue; // the solver names the unknown boundary
        for (const auto *e : {&bc.component[0], &bc.component[1], &bc.pressure})
          if (*e)
            {
              check_at_nodes(**e, &b->nodes);
              // Tractions and pressures are evaluated at edge midpoints.
              if (!(*e)->uniform_in_space())
                for (std::size_t k = 0; k < b->edge_nodes.size() / 2; ++k)
                  {
                    const double *p0 = &model.reference_position[2 * b->edge_nodes[2 * k]];
                    const double *p1 = &model.reference_position[2 * b->edge_nodes[2 * k + 1]];
                    check(**e, 0.5 * (p0[0] + p1[0]), 0.5 * (p0[1] + p1[1]));
                  }
            }
      }
    for (const auto &tool : settings.tools)
      for (int d = 0; d < 2; ++d)
        {
          if (tool.velocity[d])
            check(*tool.velocity[d], 0, 0);
          if (tool.force[d])
            check(*tool.force[d], 0, 0);
        }
  }

  std::vector<WatchedExpression> watched_expressions(const dynamics::SolverSettings &settings)
  {
    std::vector<WatchedExpression> out;
    auto add = [&](const std::optional<dynamics::Expression> &e) {
      if (e)
        out.push_back({e->entry(), e->text(), e->uniform_in_space(), &e->first_non_finite()});
    };
    for (const auto &v : settings.initial_velocity)
      add(v);
    for (const auto &bc : settings.boundary_conditions)
      add(bc.component[0]), add(bc.component[1]), add(bc.pressure);
    for (const auto &tool : settings.tools)
      for (int d = 0; d < 2; ++d)
        add(tool.velocity[d]), add(tool.force[d]);
    return out;
  }

  double effective_modulus(const double youngs_modulus, const double stiffness, const double mean_edge)
  {
    return 1 / (1 / youngs_modulus + 1 / (stiffness * spacing_per_edge * mean_edge));
  }

  std::vector<std::string> plausibility_warnings(const PlausibilityInput &in)
  {
    std::vector<std::string> warnings;
    const auto &scene = in.scene;
    const auto &model = in.model;
    const std::string file = "'" + scene.prm_file + "', ";
    const std::string unit = length_unit_name(scene.length_unit);

    // Materials: the range of the rocks, concretes, glasses, ceramics and metals
    // cfm is for, with a factor 10 of slack on either side.
    for (const auto &r : scene.model.regions)
      {
        const std::string where = file + "subsection 'Region " + r.name + "', entry ";
        const double      E_GPa = r.material.youngs_modulus / 1e9, rho = r.material.density;
        if (E_GPa < 0.1)
          warnings.push_back(where + "'Young's modulus [GPa]': E = " + number(E_GPa) +
                             " GPa is more than 10x below the moduli of rocks, concretes, glasses, "
                             "ceramics and metals (about 1 to 1000 GPa); the entry is in GPa (" +
                             number(E_GPa * 1e3) + " MPa)");
        else if (E_GPa > 1e4)
          warnings.push_back(where + "'Young's modulus [GPa]': E = " + number(E_GPa) +
                             " GPa is more than 10x above the stiffest solids (diamond: 1050 GPa); "
                             "the entry is in GPa (was " + number(E_GPa) + " meant in MPa, i.e. " +
                             number(E_GPa / 1e3) + " GPa?)");
        if (rho < 100)
          warnings.push_back(where + "'Density [kg/m^3]': " + number(rho) +
                             " kg/m^3 is more than 10x below the densities of solids (about 1000 "
                             "to 22600 kg/m^3)" +
                             (rho > 0.5 && rho < 25 ? "; in g/cm^3 it would be " + number(rho * 1e3) +
                                                        " kg/m^3" :
                                                      ""));
        else if (rho > 2.26e5)
          warnings.push_back(where + "'Density [kg/m^3]': " + number(rho) +
                             " kg/m^3 is more than 10x above the densest solid (osmium, 22600 kg/m^3)");
      }

    // Interfaces: springs per unit area k [Pa/m] in series with the bulk over the
    // spacing d = 0.59 h. Eq 5-30/5-31 give k from the rock alone, so k d / E
    // grows with the mesh size; 10 to 1000 is usual (the default scene: 18).
    // Below 0.1 the springs, not E, set the region's stiffness (often a mesh in
    // the wrong length unit); above 1e4 they only cost time step.
    for (std::size_t law = 0; law < scene.model.interface_materials.size() && law < model.laws.size(); ++law)
      {
        const auto &spec = scene.model.interface_materials[law];
        const auto &p    = model.laws[law]->properties();
        const bool  breakable = model.laws[law]->can_break();
        double      E    = 0;
        std::string region;
        for (const auto &r : scene.model.regions)
          if ((r.name == spec.region_a || r.name == spec.region_b) &&
              (E == 0 || r.material.youngs_modulus < E))
            E = r.material.youngs_modulus, region = r.name;
        // Points that start broken (a pre-cracked joint) are a joint's
        // compliance by intent, not a bonded region's stiffness: not counted.
        double      edge_sum = 0;
        std::size_t n_points = 0;
        for (std::size_t q = 0; q < model.n_interface_points; ++q)
          if (model.point_law[q] == law &&
              (q >= model.initially_broken.size() || !model.initially_broken[q]))
            edge_sum += 2 * model.point_area[q] / model.thickness, ++n_points;
        if (n_points == 0 || !(E > 0))
          continue;
        const double      h     = edge_sum / n_points;
        const double      d     = spacing_per_edge * h;
        const std::string where = file + "subsection 'Interface " + spec.region_a + "-" + spec.region_b + "'";
        for (const auto &[name, symbol, k] :
             {std::tuple<const char *, const char *, double>{"Normal stiffness [MPa/mm]", "k_t", p.normal_stiffness},
              {"Shear stiffness [MPa/mm]", "k_s", p.shear_stiffness}})
          {
            const double ratio = k * d / E;
            const std::string said = where + ", entry '" + name + "': " + symbol + " = " +
                                     number(k / 1e9) + " MPa/mm is a spring per unit interface area; over the spacing d = " +
                                     number(spacing_per_edge, 2) + " h of these interfaces (mean edge h = " +
                                     number(h / scene.length_unit) + " " + unit + ") ";
            if (ratio < 0.1)
              warnings.push_back(said + "it makes region '" + region + "' (E = " + number(E / 1e9) +
                                 " GPa) behave as E_eff = " +
                                 number(effective_modulus(E, k, h) / 1e9) + " GPa (1/E_eff = 1/E + 1/(" +
                                 symbol + " d)), more than 10x softer: the springs, not E, set its "
                                 "stiffness. Is the mesh in '" + unit + "' ('Length unit')? Else " +
                                 symbol + " >= 10 E/d = " + number(10 * E / d / 1e9) +
                                 " MPa/mm keeps E_eff within 10 % of E");
            else if (ratio > 1e4)
              warnings.push_back(said + "it is " + number(ratio, 2) + " x stiffer than region '" + region +
                                 "' (k d/E; 10 to 1000 is usual): it changes nothing but makes the "
                                 "time step " + number(std::sqrt(ratio / 100), 2) +
                                 "x shorter than k d/E = 100 would. Is the mesh in '" + unit +
                                 "' ('Length unit')?");
          }
        if (breakable)
          {
            if (p.tensile_strength > E / 10)
              warnings.push_back(where + ", entry 'Tensile strength [MPa]': t_c = " +
                                 number(p.tensile_strength / 1e6) + " MPa is above E/10 = " +
                                 number(E / 1e7) + " MPa, the theoretical strength of a solid; the "
                                 "entry is in MPa");
            const double G = model.laws[law]->fracture_energy();
            if (G < 0.1 || G > 1e6)
              warnings.push_back(where + ": the fracture energy G_f = " + number(G) +
                                 " J/m^2 ('Fracture energy [J/m^2]', or from 'Ultimate opening [um]') "
                                 "is more than 10x outside those of real materials (about 1 J/m^2 "
                                 "for glass to 1e5 J/m^2 for tough metals)");
          }
      }

    // The mesh: lab specimens to rock masses, about 1 mm to 1 km.
    double lo[2] = {1e300, 1e300}, hi[2] = {-1e300, -1e300};
    for (std::size_t n = 0; n < model.n_nodes; ++n)
      for (int k = 0; k < 2; ++k)
        lo[k] = std::min(lo[k], model.reference_position[2 * n + k]),
        hi[k] = std::max(hi[k], model.reference_position[2 * n + k]);
    const double extent = std::max(hi[0] - lo[0], hi[1] - lo[1]);
    if (extent < 1e-4 || extent > 1e4)
      warnings.push_back(file + "subsection 'Mesh', entry 'Length unit': the mesh spans " +
                         number((hi[0] - lo[0]) / scene.length_unit) + " x " +
                         number((hi[1] - lo[1]) / scene.length_unit) + " " + unit + " (" +
                         number(extent) + " m), more than 10x " +
                         (extent < 1e-4 ? "smaller than a 1 mm specimen" : "larger than a 1 km rock mass") +
                         "; is 'Length unit = " + unit + "' the unit the mesh was drawn in?");

    // The run: steps and output volume.
    const double n_steps = std::ceil(in.end_time / in.time_step);
    if (n_steps > 1e8)
      warnings.push_back(file + "subsection 'Simulation', entry 'End time [s]': " + number(in.end_time) +
                         " s in steps of " + number(in.time_step) + " s is " + number(n_steps, 3) +
                         " steps (" + number(n_steps * model.n_cells, 3) +
                         " cell-steps), more than 1e8: check End time and the time step");
    // At most one frame and one row per step.
    const double frames =
      scene.output.write_fields ?
        std::min(std::floor(in.end_time / scene.output.field_interval) + 2, n_steps + 1) :
        0;
    const double rows = std::min(std::floor(in.end_time / scene.output.series_interval) + 2, n_steps + 1);
    const double bytes  = frames * FieldWriter::frame_bytes(model, scene.output.fields) +
                         rows * TimeSeriesWriter::row_bytes(in.n_series_columns);
    if (bytes > 10e9)
      warnings.push_back(file + "subsection 'Output': the run would write about " + bytes_text(bytes) +
                         " (" + number(frames, 3) + " field frames of " +
                         bytes_text(FieldWriter::frame_bytes(model, scene.output.fields)) + ", " + number(rows, 3) +
                         " time-series rows), more than 10 GB: raise 'Field output interval [s]' "
                         "or 'Time series interval [s]', or set 'Write fields = false'");
    return warnings;
  }
} // namespace cfm::io
