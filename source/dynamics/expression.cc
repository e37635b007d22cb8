// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
#include <cfm/dynamics/expression.h>

#include <muParser.h>

#include <cmath>
#include <stdexcept>

namespace cfm::dynamics
{
  struct Expression::Impl
  {
    mu::Parser                    parser;
    mutable double                x = 0, y = 0, t = 0;
    mutable Expression::NonFinite non_finite;
  };

  Expression::Expression(const std::string &text, std::string entry)
    : impl(std::make_unique<Impl>()), source(text), where(std::move(entry))
  {
    try
      {
        impl->parser.DefineVar("x", &impl->x);
        impl->parser.DefineVar("y", &impl->y);
        impl->parser.DefineVar("t", &impl->t);
        impl->parser.DefineConst("pi", 3.14159265358979323846);
        impl->parser.SetExpr(text.empty() ? "0" : text);
        impl->parser.Eval();
        const auto used = impl->parser.GetUsedVar();
        uniform         = used.count("x") == 0 && used.count("y") == 0;
      }
    catch (const mu::Parser::exception_type &e)
      {
        throw std::invalid_argument("'" + text + "' is not a valid expression in x, y, t: " +
                                    e.GetMsg());
      }
  }

  Expression::~Expression()                                = default;
  Expression::Expression(Expression &&) noexcept            = default;
  Expression &Expression::operator=(Expression &&) noexcept = default;
  Expression::Expression(const Expression &other) : Expression(other.source, other.where) {}
  Expression &Expression::operator=(const Expression &other)
  {
    if (this != &other)
      *this = Expression(other.source, other.where);
    return *this;
  }

  double Expression::operator()(const double x, const double y, const double t) const
  {
    impl->x = x;
    impl->y = y;
    impl->t = t;
    const double value = impl->parser.Eval();
    if (!std::isfinite(value) && !impl->non_finite.seen)
      impl->non_finite = {true, x, y, t, value};
    return value;
  }

  double Expression::probe(const double x, const double y, const double t) const
  {
    impl->x = x;
    impl->y = y;
    impl->t = t;
    return impl->parser.Eval();
  }

  const Expression::NonFinite &Expression::first_non_finite() const { return impl->non_finite; }
} // namespace cfm::dynamics
