// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// `cfm params ROCK.prm`: the CFM micro-parameters of a rock from its laboratory
// properties (thesis Eq 5-11, 5-12, 5-25..5-31), for plane stress and plane strain,
// printed and written as JSON and as Interface subsections to paste into a scene.
#include <cfm/io/checks.h>
#include <cfm/io/scene.h>
#include <cfm/laws/cfm_law.h>
#include <cfm/laws/micro_parameters.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>

namespace cfm::app
{
  namespace
  {
    constexpr double e = 2.718281828459045235360287;

    std::string number(const double v)
    {
      char buffer[32];
      std::snprintf(buffer, sizeof buffer, "%.6g", v);
      return buffer;
    }

    struct Column
    {
      const char           *plane;
      laws::MicroParameters m;
      double                delta_ct = 0, delta_cs = 0, delta_ut = 0; ///< [m], 0: n/a
    };

    Column column(const io::RockInput &in, const laws::PlaneState plane)
    {
      Column c{plane == laws::PlaneState::stress ? "plane stress" : "plane strain",
               laws::micro_parameters(in.rock, plane, in.beta)};
      const double t_c = in.interface_tensile_strength, c_c = in.interface_cohesion;
      if (t_c > 0)
        {
          c.delta_ct = e * t_c / c.m.normal_stiffness; // Eq 5-4
          const double d_ut =
            laws::ultimate_opening_from_fracture_energy(c.m.fracture_energy, t_c,
                                                        c.m.normal_stiffness); // Eq 5-11
          c.delta_ut = d_ut > c.delta_ct ? d_ut : 0;
        }
      if (c_c > 0)
        c.delta_cs = e * c_c / c.m.shear_stiffness; // Eq 5-7
      return c;
    }
  } // namespace

  int params(const std::string &prm_file, std::string output)
  {
    try
      {
        const auto in = io::read_rock(prm_file);
        if (output.empty())
          output = "output/params/" + std::filesystem::path(prm_file).stem().string();
        io::check_output_directory(output, "'" + prm_file + "', --output");
        std::filesystem::create_directories(output);
        const Column cols[2] = {column(in, laws::PlaneState::stress),
                                column(in, laws::PlaneState::strain)};

        std::printf("cfm params: '%s' (E %.4g GPa, nu %.3g, sigma_t %.4g MPa, K_IC %.4g, "
                    "K_IIC %.4g MPa m^0.5, beta %.3g)\n",
                    prm_file.c_str(), in.rock.youngs_modulus / 1e9, in.rock.poissons_ratio,
                    in.rock.tensile_strength / 1e6, in.rock.mode_I_toughness / 1e6,
                    in.rock.mode_II_toughness / 1e6, in.beta);
        std::printf("  %-44s %14s %14s\n", "", cols[0].plane, cols[1].plane);
        const auto row = [&](const char *name, auto get, const double scale) {
          std::printf("  %-44s", name);
          for (const auto &c : cols)
            {
              const double v = get(c);
              if (v > 0)
                std::printf(" %14.6g", v * scale);
              else
                std::printf(" %14s", "n/a");
            }
          std::printf("\n");
        };
        row("k_t = 3 beta E^2 sigma_t/K_IC^2 [MPa/mm]", [](const Column &c) { return c.m.normal_stiffness; }, 1e-9);
        row("k_s = 3 beta G E sigma_t/K_IIC^2 [MPa/mm]", [](const Column &c) { return c.m.shear_stiffness; }, 1e-9);
        row("G_I = K_IC^2/E_bar [J/m^2]", [](const Column &c) { return c.m.mode_I_energy; }, 1);
        row("G_II = K_IIC^2/E_bar [J/m^2]", [](const Column &c) { return c.m.mode_II_energy; }, 1);
        row("G_f = G_I + G_II (Eq 5-27) [J/m^2]", [](const Column &c) { return c.m.fracture_energy; }, 1);
        row("w_I = G_I/(3 beta sigma_t) (Eq 5-25) [um]", [](const Column &c) { return c.m.thickness_I; }, 1e6);
        row("w_II = G_II/(3 beta sigma_t) [um]", [](const Column &c) { return c.m.thickness_II; }, 1e6);
        row("delta_ct = e t_c/k_t (Eq 5-4) [um]", [](const Column &c) { return c.delta_ct; }, 1e6);
        row("delta_cs = e c_c/k_s (Eq 5-7) [um]", [](const Column &c) { return c.delta_cs; }, 1e6);
        row("delta_ut from G_f (Eq 5-11) [um]", [](const Column &c) { return c.delta_ut; }, 1e6);
        if (!(in.interface_tensile_strength > 0) || !(in.interface_cohesion > 0))
          std::printf("  (delta_ct, delta_ut need 'Interface tensile strength [MPa]', delta_cs "
                      "'Interface cohesion [MPa]': they come from calibration)\n");
        for (const auto &c : cols)
          if (in.interface_tensile_strength > 0 && c.delta_ut == 0)
            std::printf("  warning (%s): G_f %.4g J/m^2 is below the hardening work t_c "
                        "delta_ct (e - 2) = %.4g J/m^2: no delta_ut > delta_ct exists; "
                        "lower t_c or raise the toughness\n",
                        c.plane, c.m.fracture_energy,
                        in.interface_tensile_strength * c.delta_ct * (e - 2));

        // JSON with every number in SI units, and the scene snippets.
        std::ofstream json(output + "/micro_parameters.json");
        json << "{\n  \"rock_file\": \"" << prm_file << "\",\n  \"beta\": " << number(in.beta);
        for (const auto &c : cols)
          {
            const std::string key = c.plane == std::string("plane stress") ? "plane_stress" :
                                                                              "plane_strain";
            json << ",\n  \"" << key << "\": {"
                 << "\"normal_stiffness_Pa_per_m\": " << number(c.m.normal_stiffness)
                 << ", \"shear_stiffness_Pa_per_m\": " << number(c.m.shear_stiffness)
                 << ", \"mode_I_energy_J_per_m2\": " << number(c.m.mode_I_energy)
                 << ", \"mode_II_energy_J_per_m2\": " << number(c.m.mode_II_energy)
                 << ", \"fracture_energy_J_per_m2\": " << number(c.m.fracture_energy)
                 << ", \"thickness_I_m\": " << number(c.m.thickness_I)
                 << ", \"thickness_II_m\": " << number(c.m.thickness_II);
            if (c.delta_ct > 0)
              json << ", \"critical_opening_m\": " << number(c.delta_ct);
            if (c.delta_cs > 0)
              json << ", \"critical_slip_m\": " << number(c.delta_cs);
            if (c.delta_ut > 0)
              json << ", \"ultimate_opening_m\": " << number(c.delta_ut);
            json << "}";

            std::ofstream snippet(output + "/interface_" + key + ".prm");
            snippet << "# From '" << prm_file << "' by cfm params (Eq 5-27, "
                    << (key == "plane_stress" ? "5-30" : "5-31") << ", beta " << number(in.beta)
                    << "), " << c.plane << ". Rename the subsection to your regions.\n"
                    << "subsection Interface <region>-<region>\n"
                    << "  set Normal stiffness [MPa/mm] = " << number(c.m.normal_stiffness * 1e-9) << "\n"
                    << "  set Shear stiffness [MPa/mm]  = " << number(c.m.shear_stiffness * 1e-9) << "\n";
            if (in.interface_tensile_strength > 0)
              snippet << "  set Tensile strength [MPa]    = " << number(in.interface_tensile_strength * 1e-6) << "\n";
            if (in.interface_cohesion > 0)
              snippet << "  set Cohesion [MPa]            = " << number(in.interface_cohesion * 1e-6) << "\n";
            snippet << "  set Fracture energy [J/m^2]   = " << number(c.m.fracture_energy) << "\n"
                    << "end\n";
          }
        json << "\n}\n";
        std::printf("written: %s/micro_parameters.json, interface_plane_stress.prm, "
                    "interface_plane_strain.prm\n",
                    output.c_str());
        return 0;
      }
    catch (const std::exception &x)
      {
        std::cerr << "cfm: error: " << x.what() << '\n';
        return 2;
      }
  }
} // namespace cfm::app
