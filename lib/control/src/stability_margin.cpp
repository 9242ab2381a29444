#include "ddmr/control/stability_margin.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <limits>
#include <numbers>

namespace ddmr::control {
namespace {

/// A real polynomial of degree < 8, c[i] the coefficient of s^i (fixed size: no heap).
struct Poly {
  std::array<double, 8> c{};
  int degree = 0;

  static Poly of(std::initializer_list<double> low_to_high) {
    Poly p;
    int i = 0;
    for (double v : low_to_high) {
      p.c[static_cast<std::size_t>(i++)] = v;
    }
    p.degree = i - 1;
    return p;
  }
  [[nodiscard]] std::complex<double> at(std::complex<double> s) const {
    std::complex<double> v = 0.0;
    for (int i = degree; i >= 0; --i) {
      v = v * s + c[static_cast<std::size_t>(i)];
    }
    return v;
  }
};

Poly operator*(const Poly& a, const Poly& b) {
  Poly p;
  p.degree = a.degree + b.degree;
  for (int i = 0; i <= a.degree; ++i) {
    for (int j = 0; j <= b.degree; ++j) {
      p.c[static_cast<std::size_t>(i + j)] +=
          a.c[static_cast<std::size_t>(i)] * b.c[static_cast<std::size_t>(j)];
    }
  }
  return p;
}

Poly operator+(const Poly& a, const Poly& b) {
  Poly p;
  p.degree = std::max(a.degree, b.degree);
  for (int i = 0; i <= p.degree; ++i) {
    p.c[static_cast<std::size_t>(i)] =
        a.c[static_cast<std::size_t>(i)] + b.c[static_cast<std::size_t>(i)];
  }
  return p;
}

/// C(s) s (tau_d s + 1): the channel's numerator over s (tau_d s + 1).
Poly channel_numerator(const PidGains& g, double tau_d) {
  return Poly::of({g.ki, g.kp + g.ki * tau_d, g.kp * tau_d + g.kd});
}

/// Every root of p in the open left half-plane (p's leading coefficient non-zero).
bool hurwitz(Poly p) {
  while (p.degree > 0 && p.c[static_cast<std::size_t>(p.degree)] == 0.0) {
    --p.degree;
  }
  const int n = p.degree;
  if (n == 0) {
    return true;
  }
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 7, 7> companion(n, n);
  companion.setZero();
  const double lead = p.c[static_cast<std::size_t>(n)];
  for (int i = 0; i < n; ++i) {
    companion(0, i) = -p.c[static_cast<std::size_t>(n - 1 - i)] / lead;
    if (i + 1 < n) {
      companion(i + 1, i) = 1.0;
    }
  }
  const Eigen::EigenSolver<decltype(companion)> solver(companion, false);
  for (int i = 0; i < n; ++i) {
    if (!(solver.eigenvalues()(i).real() < 0.0)) {
      return false;
    }
  }
  return true;
}

/// p / s (p(0) = 0).
Poly divided_by_s(const Poly& p) {
  Poly q;
  q.degree = std::max(0, p.degree - 1);
  for (int i = 1; i <= p.degree; ++i) {
    q.c[static_cast<std::size_t>(i - 1)] = p.c[static_cast<std::size_t>(i)];
  }
  return q;
}

/// L = num / den. Delay margin from every gain crossover on a log grid refined by bisection.
LoopMargins margins(Poly num, Poly den) {
  // A channel without an integral term cancels one of the plant's integrators.
  while (num.c[0] == 0.0 && den.c[0] == 0.0 && num.degree > 0 && den.degree > 0) {
    num = divided_by_s(num);
    den = divided_by_s(den);
  }
  LoopMargins m;
  m.stable_without_delay = hurwitz(num + den);
  if (!m.stable_without_delay) {
    return m;
  }
  const auto gain = [&](double w) {
    const std::complex<double> s(0.0, w);
    return std::abs(num.at(s) / den.at(s));
  };
  m.delay_margin_s = std::numeric_limits<double>::infinity();
  constexpr int kPoints = 2000;  // 250 a decade; each crossover refined by bisection
  const double lo = std::log(1e-3);
  const double hi = std::log(1e5);
  double w_prev = std::exp(lo);
  double g_prev = gain(w_prev) - 1.0;
  for (int k = 1; k <= kPoints; ++k) {
    const double w = std::exp(lo + (hi - lo) * k / kPoints);
    const double g = gain(w) - 1.0;
    if ((g_prev > 0.0) != (g > 0.0)) {
      double a = w_prev;
      double b = w;
      for (int it = 0; it < 100; ++it) {
        const double mid = std::sqrt(a * b);
        ((gain(mid) - 1.0 > 0.0) == (g_prev > 0.0) ? a : b) = mid;
      }
      const double wc = std::sqrt(a * b);
      const std::complex<double> l = num.at({0.0, wc}) / den.at({0.0, wc});
      // Phase above -pi, taken in (0, 2 pi]: the lag a delay may add before -pi is reached.
      double pm = std::arg(l) + std::numbers::pi;
      if (pm <= 0.0) {
        pm += 2.0 * std::numbers::pi;
      }
      if (pm / wc < m.delay_margin_s) {
        m.delay_margin_s = pm / wc;
        m.crossover_rad_s = wc;
        m.phase_margin_rad = pm;
      }
    }
    w_prev = w;
    g_prev = g;
  }
  return m;
}

}  // namespace

LoopMargins longitudinal_margins(const PidGains& x, const LoopPlant& plant) {
  const double td = plant.derivative_filter_tau_s;
  const Poly num = channel_numerator(x, td);
  // s (tau_d s + 1) from the channel, s (tau s + 1) from the plant.
  const Poly den = Poly::of({0.0, 1.0, td}) * Poly::of({0.0, 1.0, plant.motor_time_constant_s});
  return margins(num, den);
}

LoopMargins lateral_margins(const PidGains& y, const PidGains& theta, double v_r_m_s,
                            const LoopPlant& plant) {
  const double td = plant.derivative_filter_tau_s;
  // C_theta + v_r C_y / s = (s N_theta + v_r N_y) / (s^2 (tau_d s + 1)), times M / s.
  const Poly num = Poly::of({0.0, 1.0}) * channel_numerator(theta, td) +
                   Poly::of({v_r_m_s}) * channel_numerator(y, td);
  const Poly den = Poly::of({0.0, 0.0, 0.0, 1.0}) * Poly::of({1.0, td}) *
                   Poly::of({1.0, plant.motor_time_constant_s});
  return margins(num, den);
}

}  // namespace ddmr::control
