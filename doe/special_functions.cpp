#include "doe/special_functions.hpp"

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace bpmcal::doe {
namespace {

// Continued fraction for I_x(a, b) (A&S 26.5.8), modified Lentz evaluation.
double beta_continued_fraction(double x, double a, double b) {
  constexpr int max_iter = 10000;
  constexpr double eps = 1e-16;
  constexpr double tiny = 1e-300;
  const double qab = a + b, qap = a + 1.0, qam = a - 1.0;
  double c = 1.0;
  double d = 1.0 - qab * x / qap;
  if (std::fabs(d) < tiny) d = tiny;
  d = 1.0 / d;
  double h = d;
  for (int m = 1; m <= max_iter; ++m) {
    const double m2 = 2.0 * m;
    double aa = m * (b - m) * x / ((qam + m2) * (a + m2));
    d = 1.0 + aa * d;
    if (std::fabs(d) < tiny) d = tiny;
    c = 1.0 + aa / c;
    if (std::fabs(c) < tiny) c = tiny;
    d = 1.0 / d;
    h *= d * c;
    aa = -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2));
    d = 1.0 + aa * d;
    if (std::fabs(d) < tiny) d = tiny;
    c = 1.0 + aa / c;
    if (std::fabs(c) < tiny) c = tiny;
    d = 1.0 / d;
    const double del = d * c;
    h *= del;
    if (std::fabs(del - 1.0) < eps) break;
  }
  return h;
}

// x^a (1-x)^b / (a B(a, b)) in logs, the prefactor of the continued fraction.
double beta_front(double x, double a, double b) {
  const double lbeta = std::lgamma(a) + std::lgamma(b) - std::lgamma(a + b);
  return std::exp(a * std::log(x) + b * std::log1p(-x) - lbeta) / a;
}

// Monotone root of g(x) = target on [lo, hi] by bisection refined with the secant step.
template <class F>
double invert_monotone(F cdf, double target, double lo, double hi) {
  for (int i = 0; i < 400; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (mid == lo || mid == hi) break;
    if (cdf(mid) < target) lo = mid; else hi = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace

double incomplete_beta(double x, double a, double b) {
  if (!(a > 0.0) || !(b > 0.0) || !(x >= 0.0) || !(x <= 1.0))
    throw std::domain_error("incomplete_beta: need a, b > 0 and 0 <= x <= 1");
  if (x == 0.0) return 0.0;
  if (x == 1.0) return 1.0;
  // The fraction converges fast for x < (a+1)/(a+b+2); use the symmetry otherwise.
  if (x < (a + 1.0) / (a + b + 2.0)) return beta_front(x, a, b) * beta_continued_fraction(x, a, b);
  return 1.0 - beta_front(1.0 - x, b, a) * beta_continued_fraction(1.0 - x, b, a);
}

double f_cdf(double f, double d1, double d2) {
  if (!(f > 0.0)) return 0.0;
  if (std::isinf(f)) return 1.0;
  return incomplete_beta(d1 * f / (d1 * f + d2), 0.5 * d1, 0.5 * d2);
}

double f_sf(double f, double d1, double d2) {
  if (!(f > 0.0)) return 1.0;
  if (std::isinf(f)) return 0.0;
  return incomplete_beta(d2 / (d2 + d1 * f), 0.5 * d2, 0.5 * d1);
}

double f_quantile(double p, double d1, double d2) {
  if (!(p > 0.0 && p < 1.0)) throw std::domain_error("f_quantile: need 0 < p < 1");
  double hi = 1.0;
  while (f_cdf(hi, d1, d2) < p) hi *= 2.0;
  return invert_monotone([&](double f) { return f_cdf(f, d1, d2); }, p, 0.0, hi);
}

double t_cdf(double t, double v) {
  if (std::isinf(t)) return t > 0 ? 1.0 : 0.0;
  const double tail = 0.5 * incomplete_beta(v / (v + t * t), 0.5 * v, 0.5);  // P(T >= |t|)
  return t >= 0.0 ? 1.0 - tail : tail;
}

double t_two_sided_p(double t, double v) {
  if (std::isinf(t)) return 0.0;
  return incomplete_beta(v / (v + t * t), 0.5 * v, 0.5);
}

double t_quantile(double p, double v) {
  if (!(p > 0.0 && p < 1.0)) throw std::domain_error("t_quantile: need 0 < p < 1");
  if (p == 0.5) return 0.0;
  if (p < 0.5) return -t_quantile(1.0 - p, v);
  // Upper tail q = 1 - p; solve P(T >= t) = q on the tail function, which keeps precision
  // for p close to 1 (Lenth's simultaneous margin needs p ~ 0.998).
  const double q = 1.0 - p;
  double hi = 1.0;
  while (0.5 * incomplete_beta(v / (v + hi * hi), 0.5 * v, 0.5) > q) hi *= 2.0;
  double lo = 0.0;
  for (int i = 0; i < 400; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (mid == lo || mid == hi) break;
    if (0.5 * incomplete_beta(v / (v + mid * mid), 0.5 * v, 0.5) > q) lo = mid; else hi = mid;
  }
  return 0.5 * (lo + hi);
}

double normal_cdf(double z) { return 0.5 * std::erfc(-z / std::sqrt(2.0)); }

double normal_quantile(double p) {
  if (!(p > 0.0 && p < 1.0)) throw std::domain_error("normal_quantile: need 0 < p < 1");
  if (p > 0.5) return -normal_quantile(1.0 - p);
  // Lower tail, solved on Phi(z) = erfc(-z/sqrt 2)/2, which keeps full relative precision far
  // into the tail; Newton steps from a bracketed start, bisection as the safeguard.
  double lo = -40.0, hi = 0.0;
  double z = -std::sqrt(-2.0 * std::log(p));  // rough start, below the root
  for (int i = 0; i < 200; ++i) {
    const double f = normal_cdf(z) - p;
    if (f < 0) lo = z; else hi = z;
    const double pdf = std::exp(-0.5 * z * z) / std::sqrt(2.0 * std::numbers::pi);
    double next = z - f / pdf;
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    if (std::fabs(next - z) <= 1e-15 * std::fabs(z) + 1e-300) return next;
    z = next;
  }
  return z;
}

}  // namespace bpmcal::doe
