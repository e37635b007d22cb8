// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
#include <cfm/mesh/gmsh_session.h>

#include <gmsh.h>

#include <cstdio>
#include <mutex>

namespace cfm::mesh
{
  namespace
  {
    std::mutex gmsh_mutex;
  }

  struct GmshSession::Lock
  {
    std::lock_guard<std::mutex> guard{gmsh_mutex};
  };

  GmshSession::GmshSession() : lock(std::make_unique<Lock>())
  {
    char  name[] = "cfm";
    char *argv[] = {name, nullptr};
    gmsh::initialize(1, argv, false);
    gmsh::option::setNumber("General.Terminal", 0);
    gmsh::option::setNumber("General.Verbosity", 2); // errors and warnings to the logger
    gmsh::logger::start();
  }

  GmshSession::~GmshSession()
  {
    gmsh::logger::stop();
    gmsh::finalize();
  }

  std::string GmshSession::errors() const
  {
    std::vector<std::string> log;
    gmsh::logger::get(log);
    std::string text;
    for (const auto &line : log)
      if (line.rfind("Error", 0) == 0)
        text += (text.empty() ? "" : "\n") + line;
    if (text.empty())
      {
        std::string last;
        gmsh::logger::getLastError(last);
        text = last;
      }
    return text;
  }
} // namespace cfm::mesh
