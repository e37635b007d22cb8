// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// The MPI tests' mesh: a unit square "rock" and the 0.5 x 1 strip "strip" beside
// it (Delaunay, edges up to h), curves "left", "right" and "bottom". Meshed by
// each rank in a directory of its own (Gmsh is deterministic: every rank gets
// the same mesh, as a run reads it today).
#pragma once

#include <cfm/mesh/mesh.h>
#include <cfm/model/model.h>

#include "../support/run_helpers.h"

#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>

namespace cfm::test
{
  inline mesh::Mesh two_regions_mesh(const double h)
  {
    const auto dir = std::filesystem::temp_directory_path() /
                     ("cfm-two-regions-" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    std::ofstream(dir / "two.geo")
      << "Mesh.CharacteristicLengthMax = " << h << "; Mesh.Algorithm = 5;\n"
      << "Point(1) = {0, 0, 0}; Point(2) = {1, 0, 0}; Point(3) = {1, 1, 0}; Point(4) = {0, 1, 0};\n"
         "Point(5) = {1.5, 0, 0}; Point(6) = {1.5, 1, 0};\n"
         "Line(1) = {1, 2}; Line(2) = {2, 3}; Line(3) = {3, 4}; Line(4) = {4, 1};\n"
         "Line(5) = {2, 5}; Line(6) = {5, 6}; Line(7) = {6, 3};\n"
         "Curve Loop(1) = {1, 2, 3, 4}; Plane Surface(1) = {1};\n"
         "Curve Loop(2) = {5, 6, 7, -2}; Plane Surface(2) = {2};\n"
         "Physical Surface(\"rock\") = {1}; Physical Surface(\"strip\") = {2};\n"
         "Physical Curve(\"left\") = {4}; Physical Curve(\"right\") = {6};\n"
         "Physical Curve(\"bottom\") = {1, 5};\n";
    const auto msh  = mesh::mesh_geo_file((dir / "two.geo").string(), (dir / "cache").string());
    auto       mesh = mesh::read_gmsh(msh, 1.0);
    std::filesystem::remove_all(dir);
    return mesh;
  }

  /// Its materials: a breakable rock (CFM law RI between its cells and towards
  /// the strip) and an elastic strip.
  inline model::ModelSpec two_regions_spec()
  {
    model::ModelSpec spec;
    spec.regions = {{"rock", model::RegionType::breakable, {50e9, 0.25, 2700}},
                    {"strip", model::RegionType::elastic, {70e9, 0.3, 2500}}};
    const auto law = cfm_law(1e13, 4e12, 10e6, 30e6, 30, 50);
    spec.interface_materials = {{"rock", "rock", law}, {"rock", "strip", law}};
    return spec;
  }
} // namespace cfm::test
