#pragma once

// B-spline basis functions, after The NURBS Book (Piegl & Tiller), algorithms A2.1-A2.3.
// Free functions over a knot span; no allocation, so they are safe in a control loop.

#include <array>
#include <span>

namespace ddmr::trajectory {

/// Highest curve degree supported. Fixed so that basis work arrays live on the stack.
inline constexpr int kMaxDegree = 9;
/// Highest derivative order evaluated.
inline constexpr int kMaxDerivative = 3;

using BasisRow = std::array<double, kMaxDegree + 1>;
using BasisDerivatives = std::array<BasisRow, kMaxDerivative + 1>;

/// A2.1: the knot span index i with knots[i] <= u < knots[i+1], for a curve with
/// n+1 control points (n = control_point_count - 1) and degree p. u is clamped to the
/// valid domain [knots[p], knots[n+1]]; u at the domain end returns span n.
[[nodiscard]] int find_span(int n, int p, double u, std::span<const double> knots) noexcept;

/// A2.2: the p+1 non-zero basis functions N[span-p .. span] at u.
void basis_functions(int span, double u, int p, std::span<const double> knots,
                     BasisRow& out) noexcept;

/// A2.3: the non-zero basis functions and their derivatives up to order d (d <= 3):
/// out[k][j] = k-th derivative of N[span-p+j] at u.
void basis_function_derivatives(int span, double u, int p, int d, std::span<const double> knots,
                                BasisDerivatives& out) noexcept;

}  // namespace ddmr::trajectory
