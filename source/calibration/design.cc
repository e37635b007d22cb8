// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// The calibration mathematics of thesis Ch. 6 and 7 (spec §7): CCD, quadratic
// response surfaces by least squares, Newton for the targets, strength envelopes.
#include <cfm/calibration/design.h>

// GCC 12 reports a false -Wmaybe-uninitialized inside Eigen's AVX-512 reductions
// (the one CMakeLists.txt silences for static_solver.cc); silence it here, in the
// region of the Eigen headers where it is reported.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <Eigen/Dense>
#pragma GCC diagnostic pop

#include <algorithm>
#include <cmath>
#include <optional>
#include <iomanip>
#include <sstream>
#include <stdexcept>

namespace cfm::calibration
{
  namespace
  {
    void require(const bool ok, const std::string &what)
    {
      if (!ok)
        throw std::invalid_argument(what);
    }

    // Numbers in messages: 4 significant digits read well for coded units and MPa.
    std::string number(const double v)
    {
      std::ostringstream s;
      s << std::setprecision(4) << v;
      return s.str();
    }

    std::string point_text(const std::vector<double> &x)
    {
      std::string s = "(";
      for (std::size_t i = 0; i < x.size(); ++i)
        s += (i ? ", " : "") + number(x[i]);
      return s + ")";
    }

    std::string factor_name(const std::size_t i) { return "x" + std::to_string(i + 1); }

    // "surface 2 ('phi')" or "surface 2": 1-based like the thesis's numbering.
    std::string surface_label(const std::vector<QuadraticSurface> &surfaces, const std::size_t i)
    {
      std::string s = "surface " + std::to_string(i + 1);
      if (!surfaces[i].name().empty())
        s += " ('" + surfaces[i].name() + "')";
      return s;
    }

    // The monomials of Eq 6-17 at x, in the coefficient order of QuadraticSurface.
    Eigen::VectorXd monomials(const std::vector<double> &x)
    {
      const std::size_t k = x.size();
      Eigen::VectorXd   m(QuadraticSurface::n_coefficients(k));
      std::size_t       c = 0;
      m[c++]              = 1.0;
      for (std::size_t i = 0; i < k; ++i)
        m[c++] = x[i];
      for (std::size_t i = 0; i < k; ++i)
        for (std::size_t j = i + 1; j < k; ++j)
          m[c++] = x[i] * x[j];
      for (std::size_t i = 0; i < k; ++i)
        m[c++] = x[i] * x[i];
      return m;
    }

    // Position of b_ij (i < j) among the coefficients.
    std::size_t interaction_index(const std::size_t k, const std::size_t i, const std::size_t j)
    {
      std::size_t c = 1 + k;
      for (std::size_t a = 0; a < i; ++a)
        c += k - 1 - a;
      return c + (j - i - 1);
    }

    // The least-squares line with the checks and messages of the strength fits.
    StraightLine fit_line(const std::vector<double> &x, const std::vector<double> &y, const std::string &who)
    {
      require(x.size() == y.size(), who + ": " + std::to_string(x.size()) + " sigma_3 values but " +
                                      std::to_string(y.size()) + " sigma_1 values");
      std::vector<double> distinct = x;
      std::sort(distinct.begin(), distinct.end());
      distinct.erase(std::unique(distinct.begin(), distinct.end()), distinct.end());
      require(distinct.size() >= 2,
              who + ": needs strengths at 2 or more distinct confinements sigma_3 (got " +
                std::to_string(x.size()) + " point(s) at " + std::to_string(distinct.size()) +
                " distinct sigma_3)");
      return least_squares_line(x, y);
    }
  } // namespace

  StraightLine least_squares_line(const std::vector<double> &x, const std::vector<double> &y)
  {
    require(x.size() == y.size() && x.size() >= 2,
            "least_squares_line: needs two or more (x, y) pairs of equal count");
    const double n = static_cast<double>(x.size());
    double       mx = 0, my = 0;
    for (std::size_t i = 0; i < x.size(); ++i)
      {
        mx += x[i] / n;
        my += y[i] / n;
      }
    double sxx = 0, sxy = 0, syy = 0;
    for (std::size_t i = 0; i < x.size(); ++i)
      {
        sxx += (x[i] - mx) * (x[i] - mx);
        sxy += (x[i] - mx) * (y[i] - my);
        syy += (y[i] - my) * (y[i] - my);
      }
    require(sxx > 0, "least_squares_line: all x are equal");
    StraightLine line;
    line.slope     = sxy / sxx;
    line.intercept = my - line.slope * mx;
    // R^2 = 1 - SS_res/SS_tot, and SS_res = syy - slope sxy for the LS line.
    line.r_squared = syy > 0 ? 1.0 - std::max(0.0, syy - line.slope * sxy) / syy : 1.0;
    return line;
  }

  // ---------------------------------------------------------------------------

  const char *to_string(const PointKind kind)
  {
    switch (kind)
      {
        case PointKind::corner:
          return "corner";
        case PointKind::star:
          return "star";
        case PointKind::centre:
          return "centre";
      }
    return "?";
  }

  double star_distance(const unsigned factors)
  {
    // Rotatable CCD: alpha = (number of factorial runs)^(1/4) (NIST/SEMATECH 2003,
    // as cited in §6.2.4 and §7.2.2).
    return std::pow(std::pow(2.0, static_cast<double>(factors)), 0.25);
  }

  std::vector<DesignPoint> central_composite_design(const unsigned factors,
                                                    const unsigned centre_points)
  {
    require(factors == 2 || factors == 3,
            "central_composite_design: " + std::to_string(factors) +
              " factors; only the thesis's designs with 2 (Table 6-5) or 3 (Table 7-4) "
              "factors are provided");
    const double             alpha = star_distance(factors);
    std::vector<DesignPoint> design;
    // Corners in standard order: bit i of the run number sets x_{i+1} to +1, so x_1
    // alternates fastest, as in rows 1-4 of Table 6-5 and 1-8 of Table 7-4.
    for (unsigned run = 0; run < (1u << factors); ++run)
      {
        DesignPoint p{PointKind::corner, std::vector<double>(factors)};
        for (unsigned i = 0; i < factors; ++i)
          p.coded[i] = (run >> i) & 1u ? 1.0 : -1.0;
        design.push_back(p);
      }
    // Star points (a), (b), ...: factor by factor, -alpha then +alpha.
    for (unsigned i = 0; i < factors; ++i)
      for (const double sign : {-1.0, 1.0})
        {
          DesignPoint p{PointKind::star, std::vector<double>(factors, 0.0)};
          p.coded[i] = sign * alpha;
          design.push_back(p);
        }
    for (unsigned c = 0; c < centre_points; ++c)
      design.push_back({PointKind::centre, std::vector<double>(factors, 0.0)});
    return design;
  }

  CodedFactor CodedFactor::from_bounds(const double lower, const double upper)
  {
    require(std::isfinite(lower) && std::isfinite(upper) && lower < upper,
            "CodedFactor: the lower bound (" + number(lower) + ") must be below the upper bound (" +
              number(upper) + ")");
    // Table 6-4: the centre is "the arithmetic mean of the upper and lower bound
    // values", and the bounds are the levels -1 and +1.
    return {0.5 * (lower + upper), 0.5 * (upper - lower)};
  }

  double CodedFactor::coded(const double physical) const { return (physical - centre) / step; }

  double CodedFactor::physical(const double coded) const { return centre + step * coded; }

  std::vector<double> to_physical(const std::vector<CodedFactor> &factors,
                                  const std::vector<double>      &coded)
  {
    require(factors.size() == coded.size(),
            "to_physical: " + std::to_string(factors.size()) + " factors but a point of dimension " +
              std::to_string(coded.size()));
    std::vector<double> physical(coded.size());
    for (std::size_t i = 0; i < coded.size(); ++i)
      physical[i] = factors[i].physical(coded[i]);
    return physical;
  }

  // ---------------------------------------------------------------------------

  std::size_t QuadraticSurface::n_coefficients(const unsigned factors)
  {
    return 1 + 2 * std::size_t(factors) + std::size_t(factors) * (factors - 1) / 2;
  }

  QuadraticSurface::QuadraticSurface(const unsigned      factors,
                                     std::vector<double> coefficients,
                                     std::string         name,
                                     const FitStatistics statistics)
    : n_factors(factors)
    , coeffs(std::move(coefficients))
    , response_name(std::move(name))
    , fit(statistics)
  {
    require(factors >= 1, "QuadraticSurface: needs at least 1 factor");
    require(coeffs.size() == n_coefficients(factors),
            "QuadraticSurface: " + std::to_string(factors) + " factors take " +
              std::to_string(n_coefficients(factors)) + " coefficients (b0, b_i, b_ij, b_ii), got " +
              std::to_string(coeffs.size()));
  }

  double QuadraticSurface::linear(const unsigned i) const
  {
    require(i < n_factors, "QuadraticSurface::linear: factor index out of range");
    return coeffs[1 + i];
  }

  double QuadraticSurface::interaction(const unsigned i, const unsigned j) const
  {
    require(i < n_factors && j < n_factors && i != j,
            "QuadraticSurface::interaction: needs two different factor indices below k");
    return coeffs[interaction_index(n_factors, std::min(i, j), std::max(i, j))];
  }

  double QuadraticSurface::square(const unsigned i) const
  {
    require(i < n_factors, "QuadraticSurface::square: factor index out of range");
    return coeffs[coeffs.size() - n_factors + i];
  }

  double QuadraticSurface::value(const std::vector<double> &x) const
  {
    require(x.size() == n_factors, "QuadraticSurface::value: a point of dimension " +
                                     std::to_string(x.size()) + " for " +
                                     std::to_string(n_factors) + " factors");
    const Eigen::Map<const Eigen::VectorXd> b(coeffs.data(), coeffs.size());
    return b.dot(monomials(x));
  }

  std::vector<double> QuadraticSurface::gradient(const std::vector<double> &x) const
  {
    require(x.size() == n_factors, "QuadraticSurface::gradient: a point of dimension " +
                                     std::to_string(x.size()) + " for " +
                                     std::to_string(n_factors) + " factors");
    std::vector<double> g(n_factors);
    for (unsigned m = 0; m < n_factors; ++m)
      {
        g[m] = linear(m) + 2.0 * square(m) * x[m];
        for (unsigned o = 0; o < n_factors; ++o)
          if (o != m)
            g[m] += interaction(m, o) * x[o];
      }
    return g;
  }

  std::vector<std::string> term_names(const unsigned factors)
  {
    std::vector<std::string> names{"1"};
    for (unsigned i = 0; i < factors; ++i)
      names.push_back(factor_name(i));
    for (unsigned i = 0; i < factors; ++i)
      for (unsigned j = i + 1; j < factors; ++j)
        names.push_back(factor_name(i) + "*" + factor_name(j));
    for (unsigned i = 0; i < factors; ++i)
      names.push_back(factor_name(i) + "^2");
    return names;
  }

  QuadraticSurface fit_quadratic(const std::vector<std::vector<double>> &points,
                                 const std::vector<double>              &responses,
                                 std::string                             name)
  {
    const std::string who = "fit_quadratic" + (name.empty() ? std::string() : " ('" + name + "')");
    require(!points.empty(), who + ": no points");
    require(points.size() == responses.size(), who + ": " + std::to_string(points.size()) +
                                                  " points but " +
                                                  std::to_string(responses.size()) + " responses");
    const std::size_t k = points.front().size();
    require(k >= 1, who + ": points of dimension 0");
    for (std::size_t r = 0; r < points.size(); ++r)
      require(points[r].size() == k, who + ": point " + std::to_string(r + 1) + " has " +
                                       std::to_string(points[r].size()) + " coordinates, point 1 has " +
                                       std::to_string(k));
    const std::size_t n = points.size(), p = QuadraticSurface::n_coefficients(k);
    require(n >= p, who + ": " + std::to_string(n) + " points cannot determine the " +
                      std::to_string(p) + " coefficients of a full quadratic in " +
                      std::to_string(k) + " factors (Eq 6-17); add runs");

    Eigen::MatrixXd X(n, p);
    Eigen::VectorXd y(n);
    for (std::size_t r = 0; r < n; ++r)
      {
        X.row(r) = monomials(points[r]).transpose();
        y[r]     = responses[r];
      }
    // SVD: a tiny problem (at most 20 x 10 here), and its smallest singular vector
    // names the confounded terms when the design cannot separate them.
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd(X, Eigen::ComputeThinU | Eigen::ComputeThinV);
    const Eigen::VectorXd                  &s = svd.singularValues();
    // Coded points are O(1), so the columns are commensurate and a relative
    // threshold on the singular values is meaningful.
    if (!(s[p - 1] > 1e-10 * s[0]))
      {
        const Eigen::VectorXd    v     = svd.matrixV().col(p - 1);
        const auto               names = term_names(k);
        std::string              terms;
        for (std::size_t c = 0; c < p; ++c)
          if (std::abs(v[c]) > 0.1 * v.cwiseAbs().maxCoeff())
            terms += (terms.empty() ? "" : ", ") + names[c];
        std::size_t rank = 0;
        for (std::size_t c = 0; c < p; ++c)
          rank += s[c] > 1e-10 * s[0];
        throw std::invalid_argument(who + ": the design is rank-deficient (rank " +
                                    std::to_string(rank) + " of " + std::to_string(p) +
                                    " coefficients): the points cannot separate the terms " +
                                    terms + "; use a design with star points (CCD)");
      }
    const Eigen::VectorXd b = svd.solve(y);

    const Eigen::VectorXd residual = y - X * b;
    const double          ss_res   = residual.squaredNorm();
    const double          ss_tot   = (y.array() - y.mean()).matrix().squaredNorm();
    QuadraticSurface::FitStatistics statistics;
    statistics.points    = n;
    statistics.r_squared = ss_tot > 0 ? 1.0 - ss_res / ss_tot : (ss_res == 0 ? 1.0 : 0.0);
    statistics.residual_standard_deviation =
      n > p ? std::sqrt(ss_res / static_cast<double>(n - p)) : std::numeric_limits<double>::quiet_NaN();
    return QuadraticSurface(static_cast<unsigned>(k), std::vector<double>(b.data(), b.data() + p),
                            std::move(name), statistics);
  }

  QuadraticSurface fit_quadratic(const std::vector<DesignPoint> &design,
                                 const std::vector<double>      &responses,
                                 std::string                     name)
  {
    std::vector<std::vector<double>> points;
    for (const auto &d : design)
      points.push_back(d.coded);
    return fit_quadratic(points, responses, std::move(name));
  }

  // ---------------------------------------------------------------------------

  const char *to_string(const SolveStatus status)
  {
    switch (status)
      {
        case SolveStatus::converged:
          return "converged";
        case SolveStatus::target_unreachable:
          return "target unreachable";
        case SolveStatus::singular_jacobian:
          return "singular Jacobian";
        case SolveStatus::not_converged:
          return "not converged";
        case SolveStatus::outside_design_space:
          return "outside the design space";
      }
    return "?";
  }

  std::pair<double, double> range_over_box(const QuadraticSurface &surface, const double limit)
  {
    require(limit > 0, "range_over_box: the half-width of the box must be > 0");
    const unsigned k = surface.factors();
    // Hessian H (H_ii = 2 b_ii, H_ij = b_ij) and gradient at 0 (b_i): grad = g0 + H x.
    Eigen::MatrixXd H(k, k);
    Eigen::VectorXd g0(k);
    for (unsigned i = 0; i < k; ++i)
      {
        g0[i]   = surface.linear(i);
        H(i, i) = 2.0 * surface.square(i);
        for (unsigned j = 0; j < k; ++j)
          if (j != i)
            H(i, j) = surface.interaction(i, j);
      }
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    // Each coordinate is fixed at -limit, fixed at +limit, or free (state 0, 1, 2);
    // on the face so defined the candidate is the stationary point of the free ones.
    std::size_t n_faces = 1;
    for (unsigned i = 0; i < k; ++i)
      n_faces *= 3;
    for (std::size_t face = 0; face < n_faces; ++face)
      {
        std::vector<double>   x(k, 0.0);
        std::vector<unsigned> free;
        std::size_t           code = face;
        for (unsigned i = 0; i < k; ++i, code /= 3)
          {
            const unsigned state = code % 3;
            if (state == 2)
              free.push_back(i);
            else
              x[i] = state == 0 ? -limit : limit;
          }
        if (!free.empty())
          {
            const std::size_t f = free.size();
            Eigen::MatrixXd   A(f, f);
            Eigen::VectorXd   rhs(f);
            for (std::size_t a = 0; a < f; ++a)
              {
                rhs[a] = -g0[free[a]];
                for (unsigned j = 0; j < k; ++j)
                  if (std::find(free.begin(), free.end(), j) == free.end())
                    rhs[a] -= H(free[a], j) * x[j];
                for (std::size_t c = 0; c < f; ++c)
                  A(a, c) = H(free[a], free[c]);
              }
            const Eigen::FullPivLU<Eigen::MatrixXd> lu(A);
            // A singular face has no isolated stationary point; its extremes lie on
            // its boundary, which the lower-dimensional faces cover.
            if (!lu.isInvertible())
              continue;
            const Eigen::VectorXd xf     = lu.solve(rhs);
            bool                  inside = true;
            for (std::size_t a = 0; a < f; ++a)
              {
                inside = inside && std::abs(xf[a]) <= limit;
                x[free[a]] = xf[a];
              }
            if (!inside)
              continue;
          }
        const double v = surface.value(x);
        lo             = std::min(lo, v);
        hi             = std::max(hi, v);
      }
    return {lo, hi};
  }

  TargetSolution solve_targets(const std::vector<QuadraticSurface> &surfaces,
                               const std::vector<double>           &targets,
                               const std::vector<double>           &start,
                               const double                         limit)
  {
    const std::size_t k = surfaces.size();
    require(k >= 1, "solve_targets: no surfaces");
    require(targets.size() == k, "solve_targets: " + std::to_string(k) + " surfaces but " +
                                   std::to_string(targets.size()) + " targets");
    for (std::size_t i = 0; i < k; ++i)
      require(surfaces[i].factors() == k,
              "solve_targets: " + surface_label(surfaces, i) + " has " +
                std::to_string(surfaces[i].factors()) + " factors; " + std::to_string(k) +
                " targets need k = " + std::to_string(k) + " surfaces in k factors");
    require(start.empty() || start.size() == k,
            "solve_targets: a start point of dimension " + std::to_string(start.size()) + " for " +
              std::to_string(k) + " factors");
    require(limit > 0 && std::isfinite(limit), "solve_targets: the design-space limit must be > 0");

    TargetSolution result;
    result.coded = start.empty() ? std::vector<double>(k, 0.0) : start;
    const auto residuals = [&](const std::vector<double> &x) {
      std::vector<double> F(k);
      for (std::size_t i = 0; i < k; ++i)
        F[i] = surfaces[i].value(x) - targets[i];
      return F;
    };
    const auto squared_norm = [](const std::vector<double> &F) {
      double s = 0;
      for (const double f : F)
        s += f * f;
      return s;
    };
    const auto fail = [&](const SolveStatus status, const std::string &message) {
      result.status    = status;
      result.residuals = residuals(result.coded);
      result.message   = "solve_targets: " + message;
      return result;
    };

    // A target the surface never takes over the design space has no root there; say
    // so before Newton reports a less telling failure.
    std::vector<double> scale(k);
    for (std::size_t i = 0; i < k; ++i)
      {
        const auto [lo, hi] = range_over_box(surfaces[i], limit);
        const double slack  = 1e-12 * std::max({std::abs(lo), std::abs(hi), 1.0});
        if (targets[i] < lo - slack || targets[i] > hi + slack)
          return fail(SolveStatus::target_unreachable,
                      "target " + number(targets[i]) + " of " + surface_label(surfaces, i) +
                        " is outside the range [" + number(lo) + ", " + number(hi) +
                        "] the surface reaches over the design space |x_i| <= " + number(limit) +
                        "; widen the factor bounds or check the target");
        // Convergence is relative to the response's own size over the design space.
        scale[i] = std::max({std::abs(targets[i]), std::abs(lo), std::abs(hi), 1e-300});
      }

    constexpr unsigned max_iterations = 100;
    constexpr double   tolerance      = 1e-12; // relative to `scale`
    std::vector<double> F             = residuals(result.coded);
    for (result.iterations = 0;; ++result.iterations)
      {
        bool small = true;
        for (std::size_t i = 0; i < k; ++i)
          small = small && std::abs(F[i]) <= tolerance * scale[i];
        if (small)
          break;
        if (result.iterations == max_iterations)
          return fail(SolveStatus::not_converged,
                      "Newton did not converge in " + std::to_string(max_iterations) +
                        " iterations (last x = " + point_text(result.coded) + ")");

        Eigen::MatrixXd J(k, k);
        Eigen::VectorXd rhs(k);
        for (std::size_t i = 0; i < k; ++i)
          {
            const auto g = surfaces[i].gradient(result.coded);
            for (std::size_t j = 0; j < k; ++j)
              J(i, j) = g[j];
            rhs[i] = -F[i];
          }
        const Eigen::JacobiSVD<Eigen::MatrixXd> svd(J, Eigen::ComputeFullU | Eigen::ComputeFullV);
        const Eigen::VectorXd                  &s = svd.singularValues();
        if (!(s[k - 1] > 1e-12 * s[0]))
          {
            // The left null vector says which surfaces' gradients are dependent.
            const Eigen::VectorXd u = svd.matrixU().col(k - 1);
            std::string           which;
            for (std::size_t i = 0; i < k; ++i)
              if (std::abs(u[i]) > 0.1 * u.cwiseAbs().maxCoeff())
                which += (which.empty() ? "" : ", ") + surface_label(surfaces, i);
            return fail(SolveStatus::singular_jacobian,
                        "the Jacobian is singular at x = " + point_text(result.coded) +
                          " (iteration " + std::to_string(result.iterations) +
                          "): the gradients of " + which +
                          " are dependent there (zero or parallel); try another start point");
          }
        const Eigen::VectorXd dx = svd.solve(rhs);

        // Backtracking (Armijo on |F|^2; the Newton direction descends it at rate
        // -2|F|^2): halve the step until the residual falls enough.
        const double        f0     = squared_norm(F);
        double              lambda = 1.0;
        std::vector<double> trial(k), F_trial;
        for (;; lambda *= 0.5)
          {
            if (lambda < 1e-10)
              return fail(SolveStatus::not_converged,
                          "the line search stalled at x = " + point_text(result.coded) +
                            " with residual |F| = " + number(std::sqrt(f0)) +
                            ": the residual has a local minimum there, not a root; the targets "
                            "may not be reachable together");
            for (std::size_t j = 0; j < k; ++j)
              trial[j] = result.coded[j] + lambda * dx[j];
            F_trial = residuals(trial);
            if (squared_norm(F_trial) <= (1.0 - 1e-4 * lambda) * f0)
              break;
          }
        result.coded = trial;
        F            = F_trial;
      }

    result.residuals = F;
    // The surfaces are fitted inside |x_i| <= limit; a root outside is extrapolation.
    std::string outside;
    for (std::size_t i = 0; i < k; ++i)
      if (std::abs(result.coded[i]) > limit)
        outside += (outside.empty() ? "" : "; ") + factor_name(i) + " = " + number(result.coded[i]) +
                   " exceeds the limit " + number(limit) + " by " +
                   number(std::abs(result.coded[i]) - limit);
    if (!outside.empty())
      {
        result.status  = SolveStatus::outside_design_space;
        result.message = "solve_targets: the root " + point_text(result.coded) +
                         " lies outside the design space: " + outside +
                         " (coded units); the surfaces are extrapolated there";
        return result;
      }
    result.status = SolveStatus::converged;
    return result;
  }

  TargetSolution solve_targets_from_design_points(const std::vector<QuadraticSurface> &surfaces,
                                                  const std::vector<double>           &targets)
  {
    require(!surfaces.empty(), "solve_targets: no surfaces");
    const unsigned k     = surfaces.front().factors();
    const double   limit = star_distance(k);
    TargetSolution centre = solve_targets(surfaces, targets, {}, limit);
    if (centre.ok() || centre.status == SolveStatus::target_unreachable)
      return centre;
    std::vector<std::vector<double>> starts;
    for (unsigned mask = 0; mask < (1u << k); ++mask)
      {
        std::vector<double> x(k);
        for (unsigned i = 0; i < k; ++i)
          x[i] = (mask >> i) & 1 ? 1.0 : -1.0;
        starts.push_back(x);
      }
    for (unsigned i = 0; i < k; ++i)
      for (const double side : {-1.0, 1.0})
        {
          std::vector<double> x(k, 0.0);
          x[i] = side * limit;
          starts.push_back(x);
        }
    const auto norm = [](const std::vector<double> &x) {
      double s = 0;
      for (const double v : x)
        s += v * v;
      return std::sqrt(s);
    };
    std::optional<TargetSolution> inside, outside;
    for (const auto &x0 : starts)
      {
        TargetSolution r = solve_targets(surfaces, targets, x0, limit);
        r.start          = x0;
        if (r.ok() && (!inside || norm(r.coded) < norm(inside->coded) - 1e-9))
          inside = r;
        else if (r.status == SolveStatus::outside_design_space && !outside)
          outside = r;
      }
    if (inside)
      return *inside;
    if (outside)
      return *outside;
    centre.message += " (Newton from the " + std::to_string(starts.size()) +
                      " corner and axial points of the design found no root either)";
    return centre;
  }

  TargetSolution solve_targets(const std::vector<QuadraticSurface> &surfaces,
                               const std::vector<double>           &targets)
  {
    require(!surfaces.empty(), "solve_targets: no surfaces");
    return solve_targets(surfaces, targets, {}, star_distance(surfaces.front().factors()));
  }

  // ---------------------------------------------------------------------------

  double degrees(const double radians) { return radians * 180.0 / M_PI; }
  double radians(const double degrees) { return degrees * M_PI / 180.0; }

  double mohr_coulomb_slope(const double friction_angle)
  {
    return (1.0 + std::sin(friction_angle)) / (1.0 - std::sin(friction_angle));
  }

  MohrCoulombFit mohr_coulomb_fit(const std::vector<double> &sigma3, const std::vector<double> &sigma1)
  {
    const StraightLine line = fit_line(sigma3, sigma1, "mohr_coulomb_fit");
    require(line.slope >= 1.0,
            "mohr_coulomb_fit: the slope q = " + number(line.slope) +
              " of sigma_1 against sigma_3 is below 1 (the strength does not rise with "
              "confinement as a frictional material's does): no friction angle");
    MohrCoulombFit fit;
    fit.uniaxial_strength = line.intercept;
    fit.slope             = line.slope;
    // Invert q = (1 + sin phi)/(1 - sin phi) and sigma_c = 2 C sqrt(q) (spec §7.3).
    fit.cohesion       = line.intercept / (2.0 * std::sqrt(line.slope));
    fit.friction_angle = std::asin((line.slope - 1.0) / (line.slope + 1.0));
    fit.r_squared      = line.r_squared;
    return fit;
  }

  HoekBrownFit hoek_brown_fit(const std::vector<double> &sigma3, const std::vector<double> &sigma1)
  {
    require(sigma3.size() == sigma1.size(), "hoek_brown_fit: " + std::to_string(sigma3.size()) +
                                              " sigma_3 values but " +
                                              std::to_string(sigma1.size()) + " sigma_1 values");
    std::vector<double> y(sigma1.size());
    for (std::size_t i = 0; i < y.size(); ++i)
      {
        require(sigma1[i] >= sigma3[i], "hoek_brown_fit: point " + std::to_string(i + 1) +
                                          " has sigma_1 = " + number(sigma1[i]) +
                                          " below sigma_3 = " + number(sigma3[i]) +
                                          " (sigma_1 is the major principal stress)");
        y[i] = (sigma1[i] - sigma3[i]) * (sigma1[i] - sigma3[i]);
      }
    // (sigma_1 - sigma_3)^2 = m_i sigma_ci sigma_3 + sigma_ci^2: a straight line.
    const StraightLine line = fit_line(sigma3, y, "hoek_brown_fit");
    require(line.intercept > 0,
            "hoek_brown_fit: the intercept sigma_ci^2 of (sigma_1 - sigma_3)^2 against sigma_3 "
            "is " + number(line.intercept) +
              " <= 0, so no intact strength sigma_ci; the data do not follow the Hoek-Brown "
              "curve (check the units and that the uniaxial strength is included)");
    HoekBrownFit fit;
    fit.intact_strength = std::sqrt(line.intercept);
    fit.m_i             = line.slope / fit.intact_strength;
    fit.r_squared       = line.r_squared;
    return fit;
  }
} // namespace cfm::calibration
