#include "common/statistics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace canyon {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// Regularised lower incomplete gamma P(a, x), a > 0, x >= 0: the series
///   P = x^a e^-x / Gamma(a + 1) * sum_k x^k / ((a + 1) ... (a + k))       for x < a + 1,
/// else 1 - Q with Legendre's continued fraction (modified Lentz evaluation)
///   Gamma(a, x) = x^a e^-x / (x + 1 - a - 1 (1 - a) / (x + 3 - a - 2 (2 - a) / (x + 5 - a - ...))).
double regularizedGammaP(double a, double x) {
  if (x <= 0.0) return 0.0;
  const double log_pre = a * std::log(x) - x - std::lgamma(a);
  if (x < a + 1.0) {
    double term = 1.0 / a, sum = term;
    for (int k = 1; k < 1000; ++k) {
      term *= x / (a + k);
      sum += term;
      if (term < sum * 1e-16) break;
    }
    return std::min(1.0, sum * std::exp(log_pre));
  }
  constexpr double kTiny = 1e-300;
  double b = x + 1.0 - a, c = 1.0 / kTiny, d = 1.0 / b, h = d;
  for (int i = 1; i < 1000; ++i) {
    const double an = -i * (i - a);
    b += 2.0;
    d = an * d + b;
    if (std::abs(d) < kTiny) d = kTiny;
    c = b + an / c;
    if (std::abs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    const double del = d * c;
    h *= del;
    if (std::abs(del - 1.0) < 1e-16) break;
  }
  return std::max(0.0, 1.0 - std::exp(log_pre) * h);
}

}  // namespace

double normalQuantile(double p) {
  if (!(p > 0.0 && p < 1.0)) return p <= 0.0 ? -kInf : kInf;
  // Bisection on Phi(x) = erfc(-x / sqrt 2) / 2, then two Newton steps.
  double lo = -40.0, hi = 40.0;
  for (int i = 0; i < 200 && hi - lo > 1e-12; ++i) {
    const double mid = 0.5 * (lo + hi);
    (0.5 * std::erfc(-mid / std::sqrt(2.0)) < p ? lo : hi) = mid;
  }
  double x = 0.5 * (lo + hi);
  for (int i = 0; i < 2; ++i) {
    const double pdf = std::exp(-0.5 * x * x) / std::sqrt(2.0 * std::numbers::pi);
    if (pdf < 1e-300) break;
    x -= (0.5 * std::erfc(-x / std::sqrt(2.0)) - p) / pdf;
  }
  return x;
}

double chiSquareCdf(double x, int dof) {
  if (dof < 1) return 0.0;
  return regularizedGammaP(0.5 * dof, 0.5 * x);
}

double chiSquareQuantile(double p, int dof) {
  if (dof < 1 || !(p > 0.0 && p < 1.0)) return p <= 0.0 ? 0.0 : kInf;
  double hi = std::max(1.0, 2.0 * dof);
  while (chiSquareCdf(hi, dof) < p && hi < 1e12) hi *= 2.0;
  double lo = 0.0;
  for (int i = 0; i < 300 && hi - lo > 1e-12 * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    (chiSquareCdf(mid, dof) < p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace canyon
