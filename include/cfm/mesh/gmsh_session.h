// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// One use of the Gmsh C++ API. Gmsh is a process-wide singleton, and a failed
// gmsh::open leaves its model unusable for the next file (measured with Gmsh 4.8:
// a truncated .msh, then a good one read 0 nodes): each use initialises Gmsh and
// finalises it at the end, under one lock, so that every file starts clean.
#pragma once

#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace cfm::mesh
{
  class GmshSession
  {
  public:
    /// (No -setnumber here: Gmsh keeps those values for the rest of the process;
    /// mesh_geo_file defines a .geo's parameters ahead of it instead.)
    GmshSession();
    ~GmshSession();
    GmshSession(const GmshSession &)            = delete;
    GmshSession &operator=(const GmshSession &) = delete;

    /// Gmsh's error messages since the session started, one per line (or "").
    std::string errors() const;

  private:
    struct Lock;
    std::unique_ptr<Lock> lock;
  };
} // namespace cfm::mesh
