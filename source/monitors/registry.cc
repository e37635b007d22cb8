// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
#include <cfm/io/scene.h>
#include <cfm/monitors/monitor.h>

#include <algorithm>
#include <map>
#include <stdexcept>

namespace cfm::monitors
{
  namespace
  {
    // A function-local registry: monitors register during static initialisation,
    // in no fixed order across files.
    std::map<std::string, Registration> &registry()
    {
      static std::map<std::string, Registration> r;
      return r;
    }
  } // namespace

  bool register_monitor(Registration registration)
  {
    const std::string name = registration.name;
    if (!registry().emplace(name, std::move(registration)).second)
      throw std::logic_error("monitor '" + name + "' registered twice");
    return true;
  }

  std::vector<const Registration *> registered_monitors()
  {
    std::vector<const Registration *> out;
    for (const auto &[name, r] : registry())
      out.push_back(&r);
    return out;
  }

  const Registration *find_monitor(const std::string &name)
  {
    const auto it = registry().find(name);
    return it == registry().end() ? nullptr : &it->second;
  }

  std::string monitor_names()
  {
    std::string out;
    for (const auto &[name, r] : registry())
      out += (out.empty() ? "" : ", ") + name;
    return out;
  }

  std::string default_monitor_list()
  {
    // In a fixed order: the energy first, as time_series.csv always had it.
    std::vector<const Registration *> list;
    for (const auto &[name, r] : registry())
      if (r.by_default)
        list.push_back(&r);
    std::stable_sort(list.begin(), list.end(), [](const auto *a, const auto *b) {
      return (a->name == "energy") > (b->name == "energy");
    });
    std::string out;
    for (const auto *r : list)
      out += (out.empty() ? "" : ", ") + r->name;
    return out;
  }

  double Setup::number(const std::string &name) const
  {
    return std::stod(values.at(name)); // checked by the parameter's pattern
  }

  std::size_t Setup::tool(const std::string &monitor, const std::string &entry) const
  {
    const auto name = text(entry);
    for (std::size_t t = 0; t < tool_names.size(); ++t)
      if (tool_names[t] == name)
        return t;
    fail(monitor, entry, "'" + name + "' is not a tool of the scene");
  }

  std::size_t Setup::curve(const std::string &monitor, const std::string &entry) const
  {
    const auto name = text(entry);
    for (std::size_t b = 0; b < model.boundaries.size(); ++b)
      if (model.boundaries[b].name == name)
        return b;
    fail(monitor, entry, "'" + name + "' is not a physical curve of the mesh");
  }

  void Setup::fail(const std::string &monitor, const std::string &entry,
                   const std::string &what) const
  {
    throw io::InputError("'" + prm_file + "', subsection 'Monitor " + monitor + "', entry '" +
                         entry + "': " + what);
  }
} // namespace cfm::monitors
