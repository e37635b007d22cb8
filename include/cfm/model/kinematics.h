// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// Kinematics of one CST and of one interface edge, small-strain or co-rotational,
// as inline arithmetic that both the general code and the vector kernels use.
#pragma once

#include <cmath>

namespace cfm::model
{
  /// Strain, stress and nodal forces of a CST from its nodal displacements.
  /// g: dN_j/dX (g[0..2]) and dN_j/dY (g[3..5]) in the reference configuration;
  /// ux, uy: the three nodes' displacements; C = (C11, C12, C33); V = volume.
  ///
  /// Small strain: eps = sym(H), H = du/dX; forces f_j = -V sigma grad N_j.
  /// Co-rotational: F = I + H = R U (polar decomposition; in 2-D the rotation
  /// angle is atan2(F21 - F12, F11 + F22)); Biot strain E = U - I, S = C E, first
  /// Piola stress P = R S (exact for an isotropic C, where S and U commute, so the
  /// forces are the gradient of the energy V/2 E:C:E); f_j = -V P grad N_j. A rigid
  /// rotation of any size gives E = 0 and no force.
  struct CstState
  {
    double exx, eyy, gxy;  ///< strain in the element's frame (gxy engineering)
    double sxx, syy, sxy;  ///< V x stress in the element's frame [N m]
    double cos_r, sin_r;   ///< rotation of the element's frame
    double f[6];           ///< nodal forces (x0, y0, x1, y1, x2, y2) [N]
  };

  template <bool corotational>
  inline void cst(const double g0, const double g1, const double g2, const double g3,
                  const double g4, const double g5, const double ux0, const double uy0,
                  const double ux1, const double uy1, const double ux2, const double uy2,
                  const double C11, const double C12, const double C33, const double V,
                  CstState &s)
  {
    const double H11 = g0 * ux0 + g1 * ux1 + g2 * ux2, H12 = g3 * ux0 + g4 * ux1 + g5 * ux2;
    const double H21 = g0 * uy0 + g1 * uy1 + g2 * uy2, H22 = g3 * uy0 + g4 * uy1 + g5 * uy2;
    double       c = 1, sn = 0;
    if constexpr (corotational)
      {
        const double a = 2 + H11 + H22, b = H21 - H12; // F11 + F22, F21 - F12
        const double r = std::sqrt(a * a + b * b);
        const bool   ok = r > 0; // r = 0 only for a fully inverted element
        c  = ok ? a / r : 1.0;
        sn = ok ? b / r : 0.0;
        // U = R^T F - I, with F = I + H.
        s.exx = c * (1 + H11) + sn * H21 - 1;
        s.eyy = -sn * H12 + c * (1 + H22) - 1;
        s.gxy = 2 * (c * H12 + sn * (1 + H22));
      }
    else
      {
        s.exx = H11;
        s.eyy = H22;
        s.gxy = H12 + H21;
      }
    s.sxx   = V * (C11 * s.exx + C12 * s.eyy);
    s.syy   = V * (C12 * s.exx + C11 * s.eyy);
    s.sxy   = V * C33 * s.gxy;
    s.cos_r = c;
    s.sin_r = sn;
    // P = R S (V included).
    const double P11 = c * s.sxx - sn * s.sxy, P12 = c * s.sxy - sn * s.syy;
    const double P21 = sn * s.sxx + c * s.sxy, P22 = sn * s.sxy + c * s.syy;
    s.f[0] = -(P11 * g0 + P12 * g3), s.f[1] = -(P21 * g0 + P22 * g3);
    s.f[2] = -(P11 * g1 + P12 * g4), s.f[3] = -(P21 * g1 + P22 * g4);
    s.f[4] = -(P11 * g2 + P12 * g5), s.f[5] = -(P21 * g2 + P22 * g5);
  }

  /// Unit normal of an interface edge from A to B. Small strain: the reference
  /// normal (nx0, ny0). Co-rotational: the normal of the current mid-plane of the
  /// two faces: tangent t = T + (u_a1 + u_b1 - u_a0 - u_b0)/2 with T = X1 - X0 the
  /// reference edge (T = L (-ny0, nx0)), n = (t_y, -t_x)/|t|.
  template <bool corotational>
  inline void edge_normal(const double nx0, const double ny0, const double length,
                          const double dux, const double duy, double &nx, double &ny)
  {
    if constexpr (corotational)
      {
        const double tx = -length * ny0 + 0.5 * dux, ty = length * nx0 + 0.5 * duy;
        const double inv = 1 / std::sqrt(tx * tx + ty * ty);
        nx               = ty * inv;
        ny               = -tx * inv;
      }
    else
      {
        (void)length, (void)dux, (void)duy;
        nx = nx0;
        ny = ny0;
      }
  }
} // namespace cfm::model
