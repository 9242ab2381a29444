#pragma once

// A polynomial in Bernstein form on [0, 1]: p(t) = sum_i c_i C(n, i) t^i (1 - t)^(n - i).
// Its coefficients bound it (convex hull property), also on any sub-interval after
// restricted(), which is what the certified curvature and speed bounds are built on.
// Start-up only: allocates.

#include <utility>
#include <vector>

namespace ddmr::trajectory {

class BernsteinPolynomial {
 public:
  /// The zero polynomial of degree 0.
  BernsteinPolynomial() : c_(1, 0.0) {}
  /// Degree = coefficients.size() - 1; an empty list is the zero polynomial.
  explicit BernsteinPolynomial(std::vector<double> coefficients);

  [[nodiscard]] int degree() const noexcept { return static_cast<int>(c_.size()) - 1; }
  [[nodiscard]] const std::vector<double>& coefficients() const noexcept { return c_; }

  /// p(t) by de Casteljau (stable; also outside [0, 1], where it extrapolates).
  [[nodiscard]] double operator()(double t) const;

  /// dp/dt, of degree n - 1 (the zero polynomial for degree 0).
  [[nodiscard]] BernsteinPolynomial derivative() const;

  /// The same polynomial written with degree `degree` >= this degree.
  [[nodiscard]] BernsteinPolynomial elevated(int degree) const;

  /// q(s) = p(a + s (b - a)) for s in [0, 1]: the coefficients on [a, b].
  [[nodiscard]] BernsteinPolynomial restricted(double a, double b) const;

  /// The coefficients on [0, t] and on [t, 1] (de Casteljau subdivision).
  [[nodiscard]] std::pair<BernsteinPolynomial, BernsteinPolynomial> split(double t) const;

  [[nodiscard]] double min_coefficient() const noexcept;
  [[nodiscard]] double max_coefficient() const noexcept;

  friend BernsteinPolynomial operator*(const BernsteinPolynomial& a, const BernsteinPolynomial& b);
  friend BernsteinPolynomial operator+(const BernsteinPolynomial& a, const BernsteinPolynomial& b);
  friend BernsteinPolynomial operator-(const BernsteinPolynomial& a, const BernsteinPolynomial& b);
  friend BernsteinPolynomial operator*(double k, const BernsteinPolynomial& p);

 private:
  std::vector<double> c_;
};

}  // namespace ddmr::trajectory
