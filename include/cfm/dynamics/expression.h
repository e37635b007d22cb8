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
    /// valid expression in x, y, t (and pi).
    explicit Expression(const std::string &text);
    ~Expression();
    Expression(Expression &&) noexcept;
    Expression &operator=(Expression &&) noexcept;

    double operator()(double x, double y, double t) const;
    /// True when the value does not depend on x or y (evaluated once per step).
    bool uniform_in_space() const { return uniform; }
    const std::string &text() const { return source; }

  private:
    struct Impl;
    std::unique_ptr<Impl> impl;
    std::string           source;
    bool                  uniform = true;
  };
} // namespace cfm::dynamics
