#include "ddmr/trajectory/bernstein_polynomial.hpp"

#include <algorithm>
#include <cmath>

namespace ddmr::trajectory {
namespace {

/// C(n, k) as a double (exact up to n = 56, then correctly rounded to ~1e-16).
double binomial(int n, int k) {
  if (k < 0 || k > n) {
    return 0.0;
  }
  k = std::min(k, n - k);
  double r = 1.0;
  for (int i = 1; i <= k; ++i) {
    r = r * static_cast<double>(n - k + i) / static_cast<double>(i);
  }
  return n <= 56 ? std::round(r) : r;
}

}  // namespace

BernsteinPolynomial::BernsteinPolynomial(std::vector<double> coefficients)
    : c_(std::move(coefficients)) {
  if (c_.empty()) {
    c_.push_back(0.0);
  }
}

double BernsteinPolynomial::operator()(double t) const {
  std::vector<double> b = c_;
  const std::size_t n = b.size();
  for (std::size_t r = 1; r < n; ++r) {
    for (std::size_t i = 0; i + r < n; ++i) {
      b[i] = (1.0 - t) * b[i] + t * b[i + 1];
    }
  }
  return b[0];
}

BernsteinPolynomial BernsteinPolynomial::derivative() const {
  const int n = degree();
  if (n == 0) {
    return BernsteinPolynomial();
  }
  std::vector<double> d(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    d[i] = n * (c_[i + 1] - c_[i]);
  }
  return BernsteinPolynomial(std::move(d));
}

BernsteinPolynomial BernsteinPolynomial::elevated(int target) const {
  const int n = degree();
  if (target <= n) {
    return *this;
  }
  // c'_k = sum_i C(n, i) C(r, k - i) / C(n + r, k) c_i, with r = target - n.
  const int r = target - n;
  std::vector<double> e(static_cast<std::size_t>(target) + 1, 0.0);
  for (int k = 0; k <= target; ++k) {
    double sum = 0.0;
    for (int i = std::max(0, k - r); i <= std::min(n, k); ++i) {
      sum += binomial(n, i) * binomial(r, k - i) * c_[i];
    }
    e[k] = sum / binomial(target, k);
  }
  return BernsteinPolynomial(std::move(e));
}

std::pair<BernsteinPolynomial, BernsteinPolynomial> BernsteinPolynomial::split(double t) const {
  const std::size_t n = c_.size();
  std::vector<double> b = c_;
  std::vector<double> left(n);
  std::vector<double> right(n);
  left[0] = b[0];
  right[n - 1] = b[n - 1];
  for (std::size_t r = 1; r < n; ++r) {
    for (std::size_t i = 0; i + r < n; ++i) {
      b[i] = (1.0 - t) * b[i] + t * b[i + 1];
    }
    left[r] = b[0];
    right[n - 1 - r] = b[n - 1 - r];
  }
  return {BernsteinPolynomial(std::move(left)), BernsteinPolynomial(std::move(right))};
}

BernsteinPolynomial BernsteinPolynomial::restricted(double a, double b) const {
  if (a == 0.0 && b == 1.0) {
    return *this;
  }
  if (b <= a) {
    return BernsteinPolynomial(std::vector<double>(c_.size(), (*this)(a)));
  }
  // [0, 1] -> [a, 1] -> [a, b]; the second split point is where b lands in [a, 1].
  const BernsteinPolynomial right = a > 0.0 ? split(a).second : *this;
  const double tb = a < 1.0 ? (b - a) / (1.0 - a) : 1.0;
  return tb < 1.0 ? right.split(tb).first : right;
}

double BernsteinPolynomial::min_coefficient() const noexcept {
  return *std::min_element(c_.begin(), c_.end());
}

double BernsteinPolynomial::max_coefficient() const noexcept {
  return *std::max_element(c_.begin(), c_.end());
}

BernsteinPolynomial operator*(const BernsteinPolynomial& a, const BernsteinPolynomial& b) {
  // B_i^m B_j^n = C(m, i) C(n, j) / C(m + n, i + j) B_{i+j}^{m+n}.
  const int m = a.degree();
  const int n = b.degree();
  std::vector<double> wa(a.c_.size());
  std::vector<double> wb(b.c_.size());
  for (int i = 0; i <= m; ++i) {
    wa[i] = binomial(m, i) * a.c_[i];
  }
  for (int j = 0; j <= n; ++j) {
    wb[j] = binomial(n, j) * b.c_[j];
  }
  std::vector<double> c(static_cast<std::size_t>(m + n) + 1, 0.0);
  for (int i = 0; i <= m; ++i) {
    for (int j = 0; j <= n; ++j) {
      c[i + j] += wa[i] * wb[j];
    }
  }
  for (int k = 0; k <= m + n; ++k) {
    c[k] /= binomial(m + n, k);
  }
  return BernsteinPolynomial(std::move(c));
}

BernsteinPolynomial operator+(const BernsteinPolynomial& a, const BernsteinPolynomial& b) {
  const int n = std::max(a.degree(), b.degree());
  BernsteinPolynomial out = a.elevated(n);
  const BernsteinPolynomial eb = b.elevated(n);
  for (int i = 0; i <= n; ++i) {
    out.c_[i] += eb.c_[i];
  }
  return out;
}

BernsteinPolynomial operator-(const BernsteinPolynomial& a, const BernsteinPolynomial& b) {
  return a + (-1.0) * b;
}

BernsteinPolynomial operator*(double k, const BernsteinPolynomial& p) {
  BernsteinPolynomial out = p;
  for (double& c : out.c_) {
    c *= k;
  }
  return out;
}

}  // namespace ddmr::trajectory
