// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// A scalar function f(x, y, t) given as text (muParser syntax), e.g. "1e-3*t".
#pragma once

#include <memory>
#include <string>

namespace cfm::dynamics
{
  class Expression
  {
  public:
    /// Throws std::invalid_argument with muParser's message if the text is not a
    /// valid expression in x, y, t (and pi). `entry` says where the text came from
    /// ("'scene.prm', subsection 'Boundary top', entry 'y'"), for messages.
    explicit Expression(const std::string &text, std::string entry = "");
    ~Expression();
    Expression(Expression &&) noexcept;
    Expression &operator=(Expression &&) noexcept;
    /// A copy parses the text again (its non-finite record starts empty).
    Expression(const Expression &other);
    Expression &operator=(const Expression &other);

    /// The value; a NaN or infinite one is also recorded (first_non_finite()).
    double operator()(double x, double y, double t) const;
    /// The value, not recorded as a non-finite evaluation: for estimates made at
    /// setup over times the run may never reach (the energy floor).
    double probe(double x, double y, double t) const;
    /// True when the value does not depend on x or y (evaluated once per step).
    bool uniform_in_space() const { return uniform; }
    const std::string &text() const { return source; }
    const std::string &entry() const { return where; }

    /// The first evaluation that gave NaN or an infinite value, if any. The
    /// reference stays valid while the expression lives, also after it is moved
    /// (a time loop can watch the expressions the solver owns).
    struct NonFinite
    {
      bool   seen = false;
      double x = 0, y = 0, t = 0, value = 0;
    };
    const NonFinite &first_non_finite() const;

  private:
    struct Impl;
    std::unique_ptr<Impl> impl;
    std::string           source, where;
    bool                  uniform = true;
  };
} // namespace cfm::dynamics
