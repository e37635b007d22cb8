// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// The energy monitor of a run: judges the balance of every measured sample from
// the first step on (the solver measures the error against the largest energy the
// run has held or the scene's energy floor, never against round-off), keeps the
// largest error (NaN if the run went non-finite), and when the error crosses the
// warning or stop level names the energy term that grew.
#pragma once

#include <cfm/dynamics/explicit_solver.h>
#include <cfm/dynamics/printing.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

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
                              s.interface_dissipated, s.damping_dissipated, s.absorbed,
                              s.external_work};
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
        sound = s;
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

    /// Saves or loads its state (a checkpoint, io/state_archive.h).
    void checkpoint(io::StateArchive &a)
    {
      checkpoint_measurements(a, "energy_monitor/sound", sound);
      a.value("energy_monitor/warned", warned);
      a.value("energy_monitor/largest", largest);
      a.text("energy_monitor/message", text);
    }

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
      // (Before any sound sample, `sound` is the zero state at t = 0.)
      const Measurements &r = sound;
      struct Term
      {
        const char *name;
        double      now, then;
      } terms[] = {{"kinetic energy", s.kinetic, r.kinetic},
                   {"bulk elastic energy", s.bulk_elastic, r.bulk_elastic},
                   {"interface elastic energy", s.interface_elastic, r.interface_elastic},
                   {"contact elastic energy", s.contact_elastic, r.contact_elastic},
                   {"interface dissipation", s.interface_dissipated, r.interface_dissipated},
                   {"damping dissipation", s.damping_dissipated, r.damping_dissipated},
                   {"energy absorbed by the boundaries", s.absorbed, r.absorbed}};
      const Term *grown = &terms[0]; // a non-finite term is the one to name
      for (const auto &t : terms)
        if (!std::isfinite(grown->now))
          break;
        else if (!std::isfinite(t.now) || t.now - t.then > grown->now - grown->then)
          grown = &t;
      return "; since t = " + number(r.time) + " s the " + grown->name + " went from " +
             number(grown->then) + " to " + number(grown->now) +
             " J while the external work went from " +
             number(r.initial_energy + r.external_work) + " to " +
             number(s.initial_energy + s.external_work) + " J";
    }

    Measurements sound;
    bool         warned = false;
    double       largest    = 0;
    std::string  text;
  };

  /// The guard of a quasi-static run (doc/quasi-static.md), judged while the
  /// bodies are being loaded -- samples where the stored elastic energy is at its
  /// largest so far and has reached 5 % of the largest it ever reaches (the first
  /// contact of a platen is always dynamic and harmless; the flight of fragments
  /// after the peak is the failure, not the loading):
  /// - kinetic energy over external work: inertia;
  /// - local damping's work over external work: damping that holds back the
  ///   growth of cracks makes a specimen stronger the faster it is loaded, with
  ///   little kinetic energy (the Augig UCS at 300 mm/s: +72 % with KE/W 2e-5,
  ///   damping/W 0.19). Not judged under staged loading, whose relaxations take
  ///   each stage's kinetic energy out by design.
  class QuasiStaticGuard
  {
  public:
    QuasiStaticGuard(const double kinetic_limit, const double damping_limit)
      : limit{kinetic_limit, damping_limit}
    {}

    void update(const Measurements &s)
    {
      const double stored = s.bulk_elastic + s.interface_elastic + s.contact_elastic;
      const double work   = s.external_work + s.initial_energy;
      if (stored >= stored_max && work > 0)
        samples.push_back({stored, s.time, s.kinetic / work, s.damping_dissipated / work});
      stored_max = std::max(stored_max, stored);
    }

    /// The two ratios, over the external work.
    static constexpr int kinetic = 0, damping = 1;
    struct Verdict
    {
      double largest = 0, largest_at = 0; ///< the largest judged ratio and its time [s]
      double exceeded_at = -1;            ///< the first judged time past the limit; -1: none
    };
    /// Over the run so far (the 5 % threshold needs the largest stored energy).
    Verdict verdict(const int ratio) const
    {
      Verdict v;
      for (const auto &sample : samples)
        if (sample[0] >= 0.05 * stored_max)
          {
            const double r = sample[2 + ratio];
            if (r > v.largest)
              v.largest = r, v.largest_at = sample[1];
            if (limit[ratio] > 0 && r > limit[ratio] && v.exceeded_at < 0)
              v.exceeded_at = sample[1];
          }
      return v;
    }
    double limit_of(const int ratio) const { return limit[ratio]; }

    /// Saves or loads its samples (a checkpoint, io/state_archive.h).
    void checkpoint(io::StateArchive &a)
    {
      a.value("quasi_static_guard/stored_max", stored_max);
      a.vector("quasi_static_guard/samples", samples, io::StateArchive::same());
    }

    /// One warning per ratio past its limit, with when and by how much.
    std::vector<std::string> warnings() const
    {
      auto text = [&](const int ratio, const char *what, const char *advice) {
        const Verdict v = verdict(ratio);
        return std::string(what) + " exceeded " + number_at_most(limit[ratio]) +
               " of the external work at t = " + number_at_most(v.exceeded_at) +
               " s while the bodies were being loaded (largest " + number_at_most(v.largest) +
               " at t = " + number_at_most(v.largest_at) + " s): " + advice +
               " (doc/quasi-static.md)";
      };
      std::vector<std::string> out;
      if (verdict(kinetic).exceeded_at >= 0)
        out.push_back(text(kinetic, "the kinetic energy",
                           "inertia is in the answer; load slower or scale the masses less"));
      if (verdict(damping).exceeded_at >= 0)
        out.push_back(text(damping, "local damping's work",
                           "damping holds back crack growth, and the strength then rises "
                           "with the loading speed; load slower"));
      return out;
    }

  private:
    double                             limit[2], stored_max = 0;
    std::vector<std::array<double, 4>> samples; ///< stored energy, time, the two ratios
  };
} // namespace cfm::dynamics
