// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// The energy monitor of a run: judges the balance of every measured sample from
// the first step on (the solver measures the error against the largest energy the
// run has held or the scene's energy floor, never against round-off), keeps the
// largest error (NaN if the run went non-finite), and when the error crosses the
// warning or stop level names the energy term that grew.
#pragma once

#include <cfm/dynamics/explicit_solver.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

namespace cfm::dynamics
{
  class EnergyMonitor
  {
  public:
    enum class Verdict
    {
      ok,
      warn,     ///< the error first exceeded warn_level: print message()
      stop,     ///< the error exceeds stop_level: the answer is meaningless
      non_finite ///< a NaN or infinity in the energies
    };

    static constexpr double warn_level = 0.05, stop_level = 0.5;
    /// Below this error a sample becomes the reference the growth is measured from.
    static constexpr double sound_level = 0.01;

    Verdict update(const Measurements &s)
    {
      const double terms[] = {s.kinetic, s.bulk_elastic, s.interface_elastic, s.contact_elastic,
                              s.interface_dissipated, s.damping_dissipated, s.external_work};
      bool finite = std::isfinite(s.energy_error);
      for (const double t : terms)
        finite = finite && std::isfinite(t);
      if (!finite)
        {
          largest = std::numeric_limits<double>::quiet_NaN();
          text = "the energies became non-finite at t = " + number(s.time) + " s (step " +
                 std::to_string(s.step) + ")" + since_sound(s);
          return Verdict::non_finite;
        }
      if (!std::isnan(largest) && s.energy_error > largest)
        largest = s.energy_error;
      if (s.energy_error < sound_level)
        sound = s, have_sound = true;
      if (s.energy_error > stop_level)
        {
          text = "energy balance error " + number(s.energy_error) + " at t = " + number(s.time) +
                 " s: the run creates energy" + since_sound(s);
          return Verdict::stop;
        }
      if (s.energy_error > warn_level && !warned)
        {
          warned = true;
          text = "energy balance error " + number(s.energy_error) + " at t = " + number(s.time) +
                 " s exceeds " + number(100 * warn_level) + " %" + since_sound(s);
          return Verdict::warn;
        }
      return Verdict::ok;
    }

    /// The explanation of the last warn / stop / non_finite verdict.
    const std::string &message() const { return text; }
    /// The largest error of any sample so far; NaN once the run went non-finite.
    double largest_error() const { return largest; }

  private:
    static std::string number(const double x)
    {
      char buf[32];
      std::snprintf(buf, sizeof buf, "%.3g", x);
      return buf;
    }

    /// "; since t = ... the kinetic energy rose by ... J while the external work
    /// changed by ... J": the term that grew most since the last sound sample.
    std::string since_sound(const Measurements &s) const
    {
      const Measurements &r = sound;
      const double        t0 = have_sound ? r.time : 0.0;
      struct Term
      {
        const char *name;
        double      now, then;
      } terms[] = {{"kinetic energy", s.kinetic, have_sound ? r.kinetic : 0.0},
                   {"bulk elastic energy", s.bulk_elastic, have_sound ? r.bulk_elastic : 0.0},
                   {"interface elastic energy", s.interface_elastic,
                    have_sound ? r.interface_elastic : 0.0},
                   {"contact elastic energy", s.contact_elastic, have_sound ? r.contact_elastic : 0.0},
                   {"interface dissipation", s.interface_dissipated,
                    have_sound ? r.interface_dissipated : 0.0},
                   {"damping dissipation", s.damping_dissipated,
                    have_sound ? r.damping_dissipated : 0.0}};
      const Term *grown = nullptr;
      for (const auto &t : terms)
        if (!std::isfinite(t.now) || !grown || t.now - t.then > grown->now - grown->then)
          {
            grown = &t;
            if (!std::isfinite(t.now))
              break;
          }
      const double input_now  = s.initial_energy + s.external_work;
      const double input_then = have_sound ? r.initial_energy + r.external_work : 0.0;
      return "; since t = " + number(t0) + " s the " + grown->name + " went from " +
             number(grown->then) + " to " + number(grown->now) +
             " J while the external work went from " + number(input_then) + " to " +
             number(input_now) + " J";
    }

    Measurements sound;
    bool         have_sound = false, warned = false;
    double       largest    = 0;
    std::string  text;
  };
} // namespace cfm::dynamics
