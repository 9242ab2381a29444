#include "ddmr/trajectory/nurbs_basis.hpp"

#include <algorithm>

namespace ddmr::trajectory {

int find_span(int n, int p, double u, std::span<const double> knots) noexcept {
  if (u >= knots[n + 1]) {
    return n;
  }
  if (u <= knots[p]) {
    // Skip repeated knots at the start so that the span has non-zero width.
    int span = p;
    while (span < n && knots[span + 1] <= u) {
      ++span;
    }
    return span;
  }
  // Binary search: the first knot strictly greater than u, minus one.
  const auto first = knots.begin() + p;
  const auto last = knots.begin() + n + 2;
  const auto it = std::upper_bound(first, last, u);
  return static_cast<int>(it - knots.begin()) - 1;
}

void basis_functions(int span, double u, int p, std::span<const double> knots,
                     BasisRow& out) noexcept {
  std::array<double, kMaxDegree + 1> left{};
  std::array<double, kMaxDegree + 1> right{};
  out[0] = 1.0;
  for (int j = 1; j <= p; ++j) {
    left[j] = u - knots[span + 1 - j];
    right[j] = knots[span + j] - u;
    double saved = 0.0;
    for (int r = 0; r < j; ++r) {
      const double temp = out[r] / (right[r + 1] + left[j - r]);
      out[r] = saved + right[r + 1] * temp;
      saved = left[j - r] * temp;
    }
    out[j] = saved;
  }
}

void basis_function_derivatives(int span, double u, int p, int d, std::span<const double> knots,
                                BasisDerivatives& out) noexcept {
  // ndu holds the basis functions (upper triangle) and knot differences (lower triangle).
  std::array<std::array<double, kMaxDegree + 1>, kMaxDegree + 1> ndu{};
  std::array<double, kMaxDegree + 1> left{};
  std::array<double, kMaxDegree + 1> right{};
  ndu[0][0] = 1.0;
  for (int j = 1; j <= p; ++j) {
    left[j] = u - knots[span + 1 - j];
    right[j] = knots[span + j] - u;
    double saved = 0.0;
    for (int r = 0; r < j; ++r) {
      ndu[j][r] = right[r + 1] + left[j - r];
      const double temp = ndu[r][j - 1] / ndu[j][r];
      ndu[r][j] = saved + right[r + 1] * temp;
      saved = left[j - r] * temp;
    }
    ndu[j][j] = saved;
  }
  for (int j = 0; j <= p; ++j) {
    out[0][j] = ndu[j][p];
  }
  for (int k = 1; k <= kMaxDerivative; ++k) {
    out[k].fill(0.0);
  }
  std::array<std::array<double, kMaxDegree + 1>, 2> a{};
  for (int r = 0; r <= p; ++r) {
    int s1 = 0;
    int s2 = 1;
    a[0][0] = 1.0;
    for (int k = 1; k <= std::min(d, p); ++k) {
      double dsum = 0.0;
      const int rk = r - k;
      const int pk = p - k;
      if (r >= k) {
        a[s2][0] = a[s1][0] / ndu[pk + 1][rk];
        dsum = a[s2][0] * ndu[rk][pk];
      }
      const int j1 = rk >= -1 ? 1 : -rk;
      const int j2 = (r - 1 <= pk) ? k - 1 : p - r;
      for (int j = j1; j <= j2; ++j) {
        a[s2][j] = (a[s1][j] - a[s1][j - 1]) / ndu[pk + 1][rk + j];
        dsum += a[s2][j] * ndu[rk + j][pk];
      }
      if (r <= pk) {
        a[s2][k] = -a[s1][k - 1] / ndu[pk + 1][r];
        dsum += a[s2][k] * ndu[r][pk];
      }
      out[k][r] = dsum;
      std::swap(s1, s2);
    }
  }
  int factor = p;
  for (int k = 1; k <= std::min(d, p); ++k) {
    for (int j = 0; j <= p; ++j) {
      out[k][j] *= factor;
    }
    factor *= (p - k);
  }
}

}  // namespace ddmr::trajectory
