// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// The mathematics of the thesis's calibration (Ch. 6, 7; spec §7): the central
// composite design in coded units, the full quadratic response surface fitted by
// least squares (Eq 6-17), Newton on the surfaces for the rock's targets, and the
// strength envelopes (Mohr-Coulomb line, Hoek-Brown curve) fitted to the triaxial
// strengths of each run. Plain numbers in, plain numbers out: no simulation here.
#pragma once

#include <cstddef>
#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace cfm::calibration
{
  // ---------------------------------------------------------------------------
  // Central composite design (§6.2.4 b.1, Table 6-5; §7.2.2 b, Table 7-4)

  enum class PointKind
  {
    corner, ///< factorial point, every coded factor at +-1
    star,   ///< axial point, one factor at +-alpha, the others at 0
    centre  ///< all factors at 0 (repeated on different random assemblages)
  };

  /// "corner", "star" or "centre", the words of Table 6-5's "point type" column.
  const char *to_string(PointKind kind);

  struct DesignPoint
  {
    PointKind           kind;
    std::vector<double> coded; ///< x_1..x_k in coded units
  };

  /// alpha = (2^k)^(1/4): the star distance of a rotatable CCD on a full 2^k
  /// factorial (§6.2.4: sqrt(2) for k = 2; §7.2.2: 2^(3/4) = 1.682 for k = 3).
  double star_distance(unsigned factors);

  /// The coded design matrix of Table 6-5 (k = 2) and Table 7-4 (k = 3), row by row:
  /// the 2^k corners in standard order (x_1 alternates fastest: (-1,-1), (+1,-1),
  /// (-1,+1), (+1,+1), ...), then the 2k star points factor by factor, -alpha before
  /// +alpha, then `centre_points` centres (5 in Table 6-5, 6 in Table 7-4).
  /// Throws std::invalid_argument for k other than 2 or 3.
  std::vector<DesignPoint> central_composite_design(unsigned factors, unsigned centre_points);

  /// Coded <-> physical units of one factor (Table 6-4, 6-12, 7-3, last column:
  /// "c_c = 30.50 x [coded level] + 61.00"): x = (value - centre)/step, where the
  /// centre is the mean of the bounds and the step half their distance, so the
  /// bounds of Table 6-3/6-11/7-2 sit at x = -1 and +1.
  struct CodedFactor
  {
    double centre;
    double step; ///< physical units per coded unit, > 0

    /// From the lower and upper bound (coded -1 and +1); throws unless lower < upper.
    static CodedFactor from_bounds(double lower, double upper);

    double coded(double physical) const;
    double physical(double coded) const;
  };

  /// The physical factors of a coded point (one CodedFactor per factor).
  std::vector<double> to_physical(const std::vector<CodedFactor> &factors,
                                  const std::vector<double>      &coded);

  // ---------------------------------------------------------------------------
  // Full quadratic response surface (Eq 6-17)

  /// How well a fitted surface matches its points: R^2 = 1 - SS_res/SS_tot (1 when
  /// all responses are equal and fitted exactly) and the residual standard
  /// deviation sqrt(SS_res/(n - p)) (NaN when n = p: no degree of freedom left).
  struct SurfaceFitStatistics
  {
    double      r_squared                   = std::numeric_limits<double>::quiet_NaN();
    double      residual_standard_deviation = std::numeric_limits<double>::quiet_NaN();
    std::size_t points                      = 0; ///< 0: not fitted (printed coefficients)
  };

  /// Y = b_0 + sum_i b_i x_i + sum_{i<j} b_ij x_i x_j + sum_i b_ii x_i^2.
  /// Coefficients are stored in the order the thesis prints them (Eq 6-17..6-21,
  /// 7-1..7-3): b_0; b_1..b_k; b_12, b_13, .., b_1k, b_23, .., b_(k-1)k; b_11..b_kk.
  /// For k = 2: b0, b1, b2, b12, b11, b22. For k = 3: b0, b1, b2, b3, b12, b13, b23,
  /// b11, b22, b33.
  class QuadraticSurface
  {
  public:
    using FitStatistics = SurfaceFitStatistics;

    /// 1 + 2k + k(k-1)/2 coefficients.
    static std::size_t n_coefficients(unsigned factors);

    /// From printed coefficients (e.g. Eq 6-18). Throws std::invalid_argument if
    /// their number is not n_coefficients(factors). `name` (e.g. "C") is used in
    /// messages about this surface.
    QuadraticSurface(unsigned            factors,
                     std::vector<double> coefficients,
                     std::string         name       = {},
                     FitStatistics       statistics = {});

    unsigned                   factors() const { return n_factors; }
    const std::vector<double> &coefficients() const { return coeffs; }
    const std::string         &name() const { return response_name; }
    const FitStatistics       &statistics() const { return fit; }
    double                     r_squared() const { return fit.r_squared; }
    double residual_standard_deviation() const { return fit.residual_standard_deviation; }

    double intercept() const { return coeffs[0]; }
    double linear(unsigned i) const;                  ///< b_i, i in [0, k)
    double interaction(unsigned i, unsigned j) const; ///< b_ij, i != j in [0, k)
    double square(unsigned i) const;                  ///< b_ii, i in [0, k)

    double              value(const std::vector<double> &x) const;
    std::vector<double> gradient(const std::vector<double> &x) const;

  private:
    unsigned            n_factors;
    std::vector<double> coeffs;
    std::string         response_name;
    FitStatistics       fit;
  };

  /// The terms of the monomial basis, in coefficient order: "1", "x1", "x1*x2",
  /// "x1^2", ... (1-based factor numbers as in the thesis).
  std::vector<std::string> term_names(unsigned factors);

  /// Ordinary least squares of Eq 6-17 through the coded points (each of the same
  /// dimension k >= 1) and their responses. Throws std::invalid_argument when the
  /// sizes disagree, when there are fewer points than coefficients, or when the
  /// design cannot separate the terms (rank-deficient; the message names the terms
  /// that are confounded, e.g. corners and centres alone cannot tell x1^2 from x2^2).
  QuadraticSurface fit_quadratic(const std::vector<std::vector<double>> &points,
                                 const std::vector<double>              &responses,
                                 std::string                             name = {});
  QuadraticSurface fit_quadratic(const std::vector<DesignPoint> &design,
                                 const std::vector<double>      &responses,
                                 std::string                     name = {});

  // ---------------------------------------------------------------------------
  // Solving the surfaces for the rock's targets (§6.2.4: "solving them for
  // C = 21 MPa and phi = 53 deg")

  enum class SolveStatus
  {
    converged,            ///< root inside the design space
    target_unreachable,   ///< a target is outside its surface's range over the box
    singular_jacobian,    ///< Newton met a (numerically) singular Jacobian
    not_converged,        ///< no root found (iteration limit or stalled line search)
    outside_design_space  ///< a root was found, but some |x_i| > limit
  };
  const char *to_string(SolveStatus status);

  struct TargetSolution
  {
    SolveStatus         status;
    std::vector<double> coded;     ///< the root (or the last iterate), coded units
    std::vector<double> residuals; ///< surface value - target at `coded`
    unsigned            iterations = 0;
    std::vector<double> start;   ///< where Newton started (empty: the design centre)
    std::string         message; ///< empty when converged; otherwise what is wrong
    bool                ok() const { return status == SolveStatus::converged; }
  };

  /// The range [min, max] a surface takes over the box |x_i| <= limit. Exact: the
  /// extremes of a quadratic on a box are at a vertex or at a stationary point of
  /// its restriction to an edge, face or the interior, and all 3^k of those
  /// candidates are evaluated.
  std::pair<double, double> range_over_box(const QuadraticSurface &surface, double limit);

  /// k surfaces = k targets in k factors, by damped Newton (backtracking on the
  /// squared residual) from `start` (empty: the design centre). `limit` is the
  /// half-width of the design space in coded units (the star distance alpha for a
  /// CCD). Before iterating, each target is checked against range_over_box of its
  /// surface; after converging, the root against the box. The status and message
  /// say what went wrong; the function throws std::invalid_argument only for
  /// inconsistent arguments (counts, dimensions, limit <= 0).
  TargetSolution solve_targets(const std::vector<QuadraticSurface> &surfaces,
                               const std::vector<double>           &targets,
                               const std::vector<double>           &start,
                               double                               limit);
  /// Newton from the design centre, and where it finds no root there (a stalled
  /// line search at a local minimum of |F|, a singular Jacobian), from each
  /// factorial corner (+-1)^k and axial point (+-alpha e_i) of the central
  /// composite design: of the roots inside the design space the one nearest the
  /// centre (where the surfaces rest on most runs); else a root outside it; else
  /// the centre's failure, its message naming the starts tried. Quadratic
  /// surfaces fitted on noisy runs have such local minima, and whether Newton
  /// from the centre meets one can turn on the last digit of a run.
  TargetSolution solve_targets_from_design_points(const std::vector<QuadraticSurface> &surfaces,
                                                  const std::vector<double>           &targets);
  /// The same from the design centre with limit = star_distance(k).
  TargetSolution solve_targets(const std::vector<QuadraticSurface> &surfaces,
                               const std::vector<double>           &targets);

  // ---------------------------------------------------------------------------
  // Strength envelopes of one run's uniaxial and triaxial strengths (§6.2.4)

  /// y = intercept + slope x by least squares, with R^2 (1 when all y are equal).
  /// Throws std::invalid_argument for unequal sizes, fewer than 2 points or all x
  /// equal.
  struct StraightLine
  {
    double intercept, slope, r_squared;
  };
  StraightLine least_squares_line(const std::vector<double> &x, const std::vector<double> &y);

  double degrees(double radians);
  double radians(double degrees);

  /// q = (1 + sin phi)/(1 - sin phi), the slope of the Mohr-Coulomb line in the
  /// sigma_3-sigma_1 plane; phi in radians.
  double mohr_coulomb_slope(double friction_angle);

  struct MohrCoulombFit
  {
    double uniaxial_strength; ///< sigma_c, the intercept of sigma_1 = sigma_c + q sigma_3
    double slope;             ///< q
    double cohesion;          ///< C = sigma_c/(2 sqrt(q))
    double friction_angle;    ///< phi = asin((q - 1)/(q + 1)) [rad]
    double r_squared;         ///< of the line through the (sigma_3, sigma_1) points
    double friction_angle_degrees() const { return degrees(friction_angle); }
  };

  /// Least-squares line sigma_1 = sigma_c + q sigma_3 through the strengths at the
  /// confinements (compression positive, any consistent unit). Throws
  /// std::invalid_argument for unequal sizes, fewer than 2 distinct sigma_3, or a
  /// slope q < 1 (strength falling with confinement: no friction angle).
  MohrCoulombFit mohr_coulomb_fit(const std::vector<double> &sigma3,
                                  const std::vector<double> &sigma1);

  struct HoekBrownFit
  {
    double intact_strength; ///< sigma_ci
    double m_i;
    /// R^2 of the linear regression y = (sigma_1 - sigma_3)^2 on x = sigma_3, the
    /// goodness of fit Hoek & Brown (1980, 1997) report.
    double r_squared;
  };

  /// Intact-rock Hoek-Brown sigma_1 = sigma_3 + sigma_ci sqrt(m_i sigma_3/sigma_ci + 1),
  /// fitted the standard way (Hoek & Brown 1980, 1997): linear least squares of
  /// y = (sigma_1 - sigma_3)^2 = m_i sigma_ci x + sigma_ci^2 on x = sigma_3. Throws
  /// std::invalid_argument for unequal sizes, fewer than 2 distinct sigma_3,
  /// sigma_1 < sigma_3, or an intercept sigma_ci^2 <= 0.
  HoekBrownFit hoek_brown_fit(const std::vector<double> &sigma3, const std::vector<double> &sigma1);
} // namespace cfm::calibration
