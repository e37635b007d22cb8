// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// From a law's one point function to the forms the solver runs (law.h). Included
// by a law's source file only: the template below instantiates, for law type L,
//  - the vector kernel: a branch-free loop over a block of points that runs L's
//    point function with VectorPoint. Its common path (the first part of the
//    point function, branch-free) applies where the point's state allows it; the
//    loop keeps its results there and flags the other points;
//  - the scalar law: the same point function with ScalarPoint on a local copy of
//    the history, for the flagged points, measured steps, tests and tools.
//
// A law type L provides:
//   using Parameters = ...;            // one material's constants (doubles read
//                                      // on the common path: no bool there)
//   static constexpr unsigned n_fields; static std::vector<HistoryField> fields();
//   static constexpr unsigned common_fields; // the common path sets fields [0, this)
//   static constexpr bool common_dissipates;  // optional (false): the common path
//                                             // books dissipated energy (point.dissipate)
//   template <class P> static void respond(const Parameters &, P &point);
//   static double stored_energy(const Parameters &, double dn, double ds, const PointHistory &);
//   static double damage(const Parameters &, const PointHistory &);
//   static PointHistory initial(const Parameters &, bool broken);
//   static double max_stiffness(const Parameters &), fracture_energy(const Parameters &);
//   static bool can_break(const Parameters &);
//   static constexpr bool rate_dependent;   // dt matters (law.h)
//   static std::string energy_caveat(const Parameters &); // "" if none known
//   static CohesiveProperties properties(const Parameters &);
// and, if re-running respond on a copy of the history does not give the traction
// of the last step (a rate law),
//   static Traction current_traction(const Parameters &, double dn, double ds, const PointHistory &);
//
// In respond, `if (point.common(ok)) { point.traction(..); point.set(..); return; }`
// ends the common path: ok says whether its formulas hold for this point. The
// rest (inside `if constexpr (P::full)`) is the general law, for the others. The
// common path sets every field in [0, common_fields) and no other; a broken point
// takes the scalar law whatever ok says.
#pragma once

#include <cfm/laws/law.h>

#include <algorithm>
#include <cstring>
#include <type_traits>
#include <utility>

namespace cfm::laws
{
  /// The scalar law's view of a point: its history as a local copy.
  struct ScalarPoint
  {
    static constexpr bool full = true;
    double                delta_n, delta_s, dt;
    PointHistory         &h;
    double                tn = 0, ts = 0;

    bool          common(const bool ok) const { return ok; }
    double        get(const unsigned k) const { return h.field[k]; }
    void          set(const unsigned k, const double x) { h.field[k] = x; }
    unsigned char broken() const { return h.broken; }
    void          fail(const unsigned char mode) { h.broken = mode; }
    void          dissipate(const double e) { h.dissipated += e; }
    void          traction(const double n, const double s) { tn = n, ts = s; }
  };

  /// The vector kernel's view of point p: its history read from the state arrays,
  /// its new history written to the block's buffers next[k][i] without a
  /// condition. Only the common path runs (common() returns true, the rest of the
  /// point function is dead code); the kernel copies the buffers back once the
  /// scalar law has put the flagged points' own history there. (GCC vectorises
  /// neither a conditional store nor a store of a select, which it turns back
  /// into one; and the field pointers are copies in registers: through a struct
  /// in memory, the flag stores, unsigned char, might alias them.)
  struct VectorPoint
  {
    static constexpr bool full = false;
    double                delta_n, delta_s, dt;
    const double *const  *f; ///< f[k]: field k of every point
    const unsigned char  *broken_flag;
    double (*next)[kernel_block];
    std::size_t           p, i;
    double                tn, ts;
    double                ok; ///< 1 where the common path holds (a double: see common_point)
    double                dissipated; ///< what the common path booked [J/m^2]

    // A constructor, not an aggregate with default members: GCC zero-fills such
    // an aggregate with a memset, which stops the loop from vectorising.
    VectorPoint(const double dn, const double ds, const double dt_, const double *const *fields,
                const unsigned char *broken_, double (*next_)[kernel_block], const std::size_t p_,
                const std::size_t i_)
      : delta_n(dn), delta_s(ds), dt(dt_), f(fields), broken_flag(broken_), next(next_), p(p_),
        i(i_), tn(0), ts(0), ok(0), dissipated(0)
    {}

    bool          common(const bool holds) { return ok = holds ? 1.0 : 0.0, true; }
    double        get(const unsigned k) const { return f[k][p]; }
    void set(const unsigned k, const double x) { next[k][i] = x; } ///< k < L::common_fields
    unsigned char broken() const { return broken_flag[p]; }
    void          fail(unsigned char) {}
    void          dissipate(const double e) { dissipated += e; }
    void          traction(const double n, const double s_) { tn = n, ts = s_; }
  };

  /// Whether L's common path books dissipated energy (L::common_dissipates).
  template <class L, class = void>
  struct common_dissipates : std::false_type
  {};
  template <class L>
  struct common_dissipates<L, std::void_t<decltype(L::common_dissipates)>>
    : std::bool_constant<L::common_dissipates>
  {};

  template <class L>
  class KernelOf final : public LawKernel
  {
    static_assert(L::common_fields <= L::n_fields && L::n_fields <= max_history_fields);

  public:
    using Parameters = typename L::Parameters;

    explicit KernelOf(const std::vector<const Parameters *> &by_material)
    {
      // One parameter set when every material of this law type has the same
      // constants (R6's all-breakable strip: three interface materials, one law):
      // the loop then reads them as constants instead of gathering them per point.
      // Compared byte for byte: a difference in padding only costs that speed.
      const Parameters *shared = nullptr;
      bool              equal  = true;
      for (const auto *p : by_material)
        if (p && !shared)
          shared = p;
        else if (p)
          equal = equal && std::memcmp(static_cast<const void *>(shared),
                                       static_cast<const void *>(p), sizeof(Parameters)) == 0;
      if (shared)
        first = *shared;
      one = shared && equal;
      if (one)
        table.assign(1, first);
      else
        for (const auto *p : by_material)
          table.push_back(p ? *p : first); // other laws' materials: never read
    }

    void run(const PointBlock &b, const bool general, double *stored) const override
    {
      if (general)
        {
          for (std::size_t p = b.begin; p < b.end; ++p)
            scalar(b, p, stored);
          return;
        }
      unsigned char  other[kernel_block];
      // The common fields' new values, then (a law whose common path dissipates)
      // the new dissipated energy in the last row.
      double         next[n_next > 0 ? n_next : 1][kernel_block];
      const unsigned    n_other = several_materials_pass(b, other, next);
      const std::size_t n       = b.end - b.begin;
      if (n_other > 0)
        for (std::size_t i = 0; i < n; ++i)
          if (other[i])
            {
              // The scalar law on the untouched history; its result goes where
              // the copy below takes it from.
              scalar(b, b.begin + i, nullptr);
              for (unsigned k = 0; k < L::common_fields; ++k)
                next[k][i] = b.state.field[k][b.begin + i];
              if constexpr (dissipates)
                next[L::common_fields][i] = b.state.dissipated[b.begin + i];
            }
      for (unsigned k = 0; k < L::common_fields; ++k)
        std::copy_n(next[k], n, b.state.field[k] + b.begin);
      if constexpr (dissipates)
        std::copy_n(next[L::common_fields], n, b.state.dissipated + b.begin);
    }

  private:
    static constexpr bool     dissipates = common_dissipates<L>::value;
    static constexpr unsigned n_next     = L::common_fields + (dissipates ? 1 : 0);
    std::vector<Parameters>   table;
    Parameters              first{};
    bool                    one = true;

    const Parameters &parameters(const PointBlock &b, const std::size_t p) const
    {
      return table[one ? 0 : b.point_law[p]];
    }

    /// The traction of one point on the common path and what the kernel keeps of it.
    struct CommonResult
    {
      double tn, ts, ok, dissipated;
    };

    /// The point function on the common path, for the loop below. A function of
    /// its own so that the VectorPoint is its local, not the loop body's (GCC
    /// turns an addressable local of an `omp simd` body into a per-lane array
    /// before it inlines), and `ok` a double: GCC 12 does not vectorise the
    /// thesis's law with a bool passed through a struct (a select of masks).
    static CommonResult common_point(const Parameters &q, const double dn, const double ds,
                                     const double dt, const double *const *f,
                                     const unsigned char *brk,
                                     double (*next)[kernel_block], const std::size_t p,
                                     const std::size_t i)
    {
      VectorPoint pt(dn, ds, dt, f, brk, next, p, i);
      L::respond(q, pt);
      return {pt.tn, pt.ts, pt.ok, pt.dissipated};
    }

    /// The vector pass over the block: with one parameter set as constants;
    /// with several, over each run of points of one material as constants where
    /// the runs are long (materials are regions: their points are mostly
    /// contiguous), else gathering each point's (GCC vectorises that gather for
    /// the thesis's law, not for RD-F's larger set).
    unsigned several_materials_pass(const PointBlock &b, unsigned char *__restrict other,
                                    double (*__restrict next)[kernel_block]) const
    {
      if (one)
        return vector_pass<true>(b, b.begin, b.end, table.data(), other, next);
      std::size_t runs = 1;
      for (std::size_t p = b.begin + 1; p < b.end; ++p)
        runs += b.point_law[p] != b.point_law[p - 1];
      if (32 * runs > b.end - b.begin)
        return vector_pass<false>(b, b.begin, b.end, table.data(), other, next);
      unsigned n_other = 0;
      for (std::size_t lo = b.begin; lo < b.end;)
        {
          const unsigned law = b.point_law[lo];
          std::size_t    hi  = lo + 1;
          while (hi < b.end && b.point_law[hi] == law)
            ++hi;
          n_other += vector_pass<true>(b, lo, hi, table.data() + law, other, next);
          lo = hi;
        }
      return n_other;
    }

    /// Points [lo, hi) of the block; one_law: all of the material *parameters,
    /// else each of its own (parameters indexed by point_law).
    template <bool one_law>
    unsigned vector_pass(const PointBlock &b, const std::size_t lo, const std::size_t hi,
                         const Parameters *__restrict parameters, unsigned char *__restrict other,
                         double (*__restrict next)[kernel_block]) const
    {
      const Parameters *__restrict laws = parameters;
      const unsigned *__restrict point_law = b.point_law;
      const double *__restrict jump       = b.jump;
      double *__restrict traction         = b.traction;
      const unsigned char *__restrict brk = b.state.broken;
      [[maybe_unused]] const double *__restrict dissipated = b.state.dissipated;
      const double *f[max_history_fields];
      for (unsigned k = 0; k < max_history_fields; ++k)
        f[k] = b.state.field[k];
      const std::size_t begin = b.begin;
      const double      dt      = b.dt;
      unsigned          n_other = 0;
#pragma omp simd reduction(+ : n_other)
      for (std::size_t p = lo; p < hi; ++p)
        {
          const Parameters &q  = laws[one_law ? 0 : point_law[p]];
          const std::size_t i  = p - begin;
          const auto        r  = common_point(q, jump[2 * i], jump[2 * i + 1], dt, f, brk, next, p, i);
          if constexpr (dissipates)
            next[L::common_fields][i] = dissipated[p] + r.dissipated;
          traction[2 * i]     = r.tn;
          traction[2 * i + 1] = r.ts;
          // A broken point always takes the scalar law, whatever the law's common
          // path says: only there is a point whose faces went to contact skipped.
          const bool flagged = (r.ok == 0.0) | (brk[p] != 0);
          other[i]           = flagged;
          n_other += flagged;
        }
      return n_other;
    }

    void scalar(const PointBlock &b, const std::size_t p, double *stored) const
    {
      const std::size_t i = p - b.begin;
      if (b.released && b.released[p] == 2) // its faces are in general contact
        {
          b.traction[2 * i] = b.traction[2 * i + 1] = 0.0;
          return;
        }
      const Parameters &q = parameters(b, p);
      PointHistory      h;
      for (unsigned k = 0; k < L::n_fields; ++k)
        h.field[k] = b.state.field[k][p];
      h.dissipated = b.state.dissipated[p];
      h.broken     = b.state.broken[p];
      const double dn = b.jump[2 * i], ds = b.jump[2 * i + 1];
      ScalarPoint  pt{dn, ds, b.dt, h};
      L::respond(q, pt);
      for (unsigned k = 0; k < L::n_fields; ++k)
        b.state.field[k][p] = h.field[k];
      b.state.dissipated[p] = h.dissipated;
      b.state.broken[p]     = h.broken;
      b.traction[2 * i]     = pt.tn;
      b.traction[2 * i + 1] = pt.ts;
      if (stored)
        *stored += b.area[p / 2] * L::stored_energy(q, dn, ds, h);
    }
  };

  /// Whether L has its own current_traction (law_kernel.h's header comment).
  template <class L, class = void>
  struct has_current_traction : std::false_type
  {};
  template <class L>
  struct has_current_traction<
    L, std::void_t<decltype(L::current_traction(std::declval<const typename L::Parameters &>(),
                                                0.0, 0.0, std::declval<const PointHistory &>()))>>
    : std::true_type
  {};

  /// Whether L has a response time of its opening rate (rate_time, set_rate_time).
  template <class L, class = void>
  struct has_rate_time : std::false_type
  {};
  template <class L>
  struct has_rate_time<
    L, std::void_t<decltype(L::rate_time(std::declval<const typename L::Parameters &>()))>>
    : std::true_type
  {};

  /// One material's law of type L, as the solver and the tools see it.
  template <class L>
  class LawOf final : public Law
  {
  public:
    using Parameters = typename L::Parameters;

    LawOf(std::string name, const Parameters &p)
      : law_name(std::move(name)), parameters(p), field_list(L::fields())
    {}

    const Parameters &law_parameters() const { return parameters; }

    const std::string &name() const override { return law_name; }
    const std::vector<HistoryField> &history_fields() const override { return field_list; }
    CohesiveProperties properties() const override { return L::properties(parameters); }
    double max_stiffness() const override { return L::max_stiffness(parameters); }
    bool   can_break() const override { return L::can_break(parameters); }
    bool   rate_dependent() const override { return L::rate_dependent; }
    double fracture_energy() const override { return L::fracture_energy(parameters); }
    PointHistory initial(const bool broken) const override
    {
      return L::initial(parameters, broken);
    }
    Traction evaluate(const double dn, const double ds, const double dt,
                      PointHistory &h) const override
    {
      ScalarPoint pt{dn, ds, dt, h};
      L::respond(parameters, pt);
      return {pt.tn, pt.ts};
    }
    Traction traction(const double dn, const double ds, const PointHistory &h) const override
    {
      if constexpr (has_current_traction<L>::value)
        return L::current_traction(parameters, dn, ds, h);
      else
        {
          PointHistory copy = h;
          ScalarPoint  pt{dn, ds, 0.0, copy};
          L::respond(parameters, pt);
          return {pt.tn, pt.ts};
        }
    }
    double stored_energy(const double dn, const double ds, const PointHistory &h) const override
    {
      return L::stored_energy(parameters, dn, ds, h);
    }
    double damage(const PointHistory &h) const override { return L::damage(parameters, h); }
    std::string energy_caveat() const override { return L::energy_caveat(parameters); }
    double      rate_time() const override
    {
      if constexpr (has_rate_time<L>::value)
        return L::rate_time(parameters);
      else
        return 0;
    }
    std::shared_ptr<const Law> with_rate_time(const double tau) const override
    {
      if constexpr (has_rate_time<L>::value)
        {
          Parameters p = parameters;
          L::set_rate_time(p, tau);
          return std::make_shared<LawOf<L>>(law_name, p);
        }
      else
        return nullptr;
    }
    std::unique_ptr<LawKernel> kernel(const std::vector<const Law *> &laws) const override
    {
      std::vector<const Parameters *> by_material;
      for (const Law *law : laws)
        {
          const auto *mine = dynamic_cast<const LawOf<L> *>(law);
          by_material.push_back(mine ? &mine->parameters : nullptr);
        }
      return std::make_unique<KernelOf<L>>(by_material);
    }

  private:
    std::string               law_name;
    Parameters                parameters;
    std::vector<HistoryField> field_list;
  };
} // namespace cfm::laws
