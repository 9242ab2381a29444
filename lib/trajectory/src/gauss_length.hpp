#pragma once

// The arc length of a short piece of a curve by 5-point Gauss-Legendre quadrature, for the
// profiles' steps between neighbouring samples (exact to rounding where |C'| is smooth on
// the piece: inside one knot span and away from a zero of C').

#include "ddmr/trajectory/nurbs_curve.hpp"

namespace ddmr::trajectory {

inline double gauss5_length(const NurbsCurve& curve, double u0, double u1) noexcept {
  constexpr double kX[3] = {0.0, 0.5384693101056831, 0.9061798459386640};
  constexpr double kW[3] = {0.5688888888888889, 0.4786286704993665, 0.2369268850561891};
  const double half = 0.5 * (u1 - u0);
  const double mid = 0.5 * (u0 + u1);
  double sum = kW[0] * curve.derivatives(mid, 1)[1].norm();
  for (int i = 1; i < 3; ++i) {
    sum += kW[i] * (curve.derivatives(mid - half * kX[i], 1)[1].norm() +
                    curve.derivatives(mid + half * kX[i], 1)[1].norm());
  }
  return sum * half;
}

}  // namespace ddmr::trajectory
