// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
#include <cfm/laws/law.h>

#include <algorithm>
#include <stdexcept>

namespace cfm::laws
{
  namespace
  {
    // A function-local registry: laws register during static initialisation, in
    // whatever order the linker puts their files.
    std::map<std::string, LawRegistration> &registry()
    {
      static std::map<std::string, LawRegistration> laws;
      return laws;
    }
  } // namespace

  bool register_law(LawRegistration registration)
  {
    const std::string name = registration.name;
    // Two laws may share an entry (every Interface subsection declares it once)
    // only with the same default and pattern.
    for (const auto &[other, r] : registry())
      for (const auto &e : r.entries)
        for (const auto &mine : registration.entries)
          if (e.name == mine.name &&
              (e.default_value != mine.default_value || e.pattern != mine.pattern))
            throw std::logic_error("laws '" + other + "' and '" + name + "' declare entry '" +
                                   e.name + "' with different defaults or patterns");
    if (!registry().emplace(name, std::move(registration)).second)
      throw std::logic_error("law '" + name + "' registered twice");
    return true;
  }

  std::vector<const LawRegistration *> registered_laws()
  {
    std::vector<const LawRegistration *> out;
    for (const auto &[name, r] : registry())
      out.push_back(&r);
    return out;
  }

  const LawRegistration *find_law(const std::string &name)
  {
    const auto it = registry().find(name);
    return it == registry().end() ? nullptr : &it->second;
  }

  std::string law_names(const std::string &separator)
  {
    std::string s;
    for (const auto &[name, r] : registry())
      s += (s.empty() ? "" : separator) + name;
    return s;
  }

  double LawInput::number(const std::string &entry) const
  {
    const std::string t = text(entry);
    try
      {
        std::size_t used = 0;
        const double x   = std::stod(t, &used);
        if (used == t.size())
          return x;
      }
    catch (const std::exception &)
      {
      }
    fail(entry, "'" + t + "' is not a number");
  }

  bool LawInput::flag(const std::string &entry) const
  {
    const std::string t = text(entry);
    if (t == "true" || t == "yes")
      return true;
    if (t == "false" || t == "no")
      return false;
    fail(entry, "'" + t + "' is not true or false");
  }

  std::string LawInput::text(const std::string &entry) const
  {
    const auto it = values.find(entry);
    if (it == values.end())
      throw std::logic_error("law entry '" + entry + "' is not declared");
    return it->second;
  }

  void LawInput::fail(const std::string &entry, const std::string &what) const
  {
    throw std::invalid_argument(where + (entry.empty() ? "" : ", entry '" + entry + "'") +
                                ": " + what);
  }

  std::shared_ptr<const Law> make_law(const std::string                        &name,
                                      const CohesiveProperties                 &properties,
                                      const std::map<std::string, std::string> &values)
  {
    const LawRegistration *r = find_law(name);
    if (!r)
      throw std::invalid_argument("unknown law '" + name + "' (registered: " +
                                  law_names(", ") + ")");
    LawInput in{properties, {}, "law '" + name + "'"};
    for (const auto &e : r->entries)
      in.values[e.name] = e.default_value;
    for (const auto &[k, v] : values)
      {
        if (!in.values.count(k))
          throw std::invalid_argument("law '" + name + "' has no entry '" + k + "'");
        in.values[k] = v;
      }
    return r->create(in);
  }
} // namespace cfm::laws
