#include "calibration/labdata/weibull_fit.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <numeric>

namespace bpmcal::calib {

double weibull_cdf(double x, double k, double s) { return x <= 0 ? 0.0 : -std::expm1(-std::pow(x / s, k)); }

double weibull_log_likelihood(const std::vector<double>& f, const std::vector<double>& c, double k, double s) {
  double l = 0.0;
  for (double x : f) l += std::log(k / s) + (k - 1.0) * std::log(x / s) - std::pow(x / s, k);
  for (double x : c) l -= std::pow(x / s, k);
  return l;
}

double weibull_scale_for_shape(const std::vector<double>& f, const std::vector<double>& c, double k) {
  // s^k = sum_all x^k / r, computed relative to the largest value against overflow.
  double m = 0.0;
  for (double x : f) m = std::max(m, x);
  for (double x : c) m = std::max(m, x);
  double sum = 0.0;
  for (double x : f) sum += std::pow(x / m, k);
  for (double x : c) sum += std::pow(x / m, k);
  return m * std::pow(sum / static_cast<double>(f.size()), 1.0 / k);
}

double normal_quantile(double p) {
  // Phi(z) = erfc(-z / sqrt 2) / 2 is increasing; bisection to the last bit.
  double lo = -40.0, hi = 40.0;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (0.5 * std::erfc(-mid / std::numbers::sqrt2) < p) lo = mid;
    else hi = mid;
  }
  return 0.5 * (lo + hi);
}

namespace {

double bisect(const std::function<double(double)>& g, double lo, double hi) {
  // g(lo) and g(hi) of opposite signs.
  double glo = g(lo);
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    const double gm = g(mid);
    if ((gm < 0) == (glo < 0)) {
      lo = mid;
      glo = gm;
    } else {
      hi = mid;
    }
    if (hi - lo <= 1e-15 * std::fabs(hi)) break;
  }
  return 0.5 * (lo + hi);
}

}  // namespace

WeibullFit fit_weibull(const std::vector<double>& failures, const std::vector<double>& censored, double confidence,
                       bool likelihood_ratio) {
  WeibullFit w;
  w.failures = static_cast<int>(failures.size());
  w.censored = static_cast<int>(censored.size());
  w.confidence = confidence;
  if (failures.size() < 2) {
    w.message = "needs at least two failures";
    return w;
  }
  for (double x : failures)
    if (!(x > 0) || !std::isfinite(x)) {
      w.message = "values must be positive and finite";
      return w;
    }
  for (double x : censored)
    if (!(x > 0) || !std::isfinite(x)) {
      w.message = "values must be positive and finite";
      return w;
    }
  const double r = static_cast<double>(failures.size());
  double gm = 0.0;
  for (double x : failures) gm += std::log(x);
  gm = std::exp(gm / r);
  std::vector<double> yf, yc;
  for (double x : failures) yf.push_back(x / gm);
  for (double x : censored) yc.push_back(x / gm);
  // Shape equation on y (mean_f ln y = 0 by construction, up to rounding: kept explicitly).
  double mlf = 0.0;
  for (double y : yf) mlf += std::log(y);
  mlf /= r;
  auto g = [&](double lnk) {
    const double k = std::exp(lnk);
    double ymax = 0.0;
    for (double y : yf) ymax = std::max(ymax, y);
    for (double y : yc) ymax = std::max(ymax, y);
    double a = 0.0, b = 0.0;
    auto add = [&](double y) {
      const double p = std::pow(y / ymax, k);
      a += p * std::log(y);
      b += p;
    };
    for (double y : yf) add(y);
    for (double y : yc) add(y);
    return a / b - 1.0 / k - mlf;
  };
  const double lo = std::log(1e-3), hi = std::log(1e3);
  if (!(g(lo) < 0 && g(hi) > 0)) {
    w.message = "no finite shape maximises the likelihood (all failures equal?)";
    return w;
  }
  const double k = std::exp(bisect(g, lo, hi));
  const double s = weibull_scale_for_shape(yf, yc, k) * gm;
  w.ok = true;
  w.shape = k;
  w.scale = s;
  w.log_likelihood = weibull_log_likelihood(failures, censored, k, s);
  w.mean = s * std::tgamma(1.0 + 1.0 / k);
  w.median = s * std::pow(std::log(2.0), 1.0 / k);

  // Observed information at the MLE (second derivatives of log L in (k, s)).
  double Sz = 0, Szu = 0, Szuu = 0;
  auto acc = [&](double x) {
    const double u = std::log(x / s), z = std::pow(x / s, k);
    Sz += z;
    Szu += z * u;
    Szuu += z * u * u;
  };
  for (double x : failures) acc(x);
  for (double x : censored) acc(x);
  const double Hkk = -r / (k * k) - Szuu;
  const double Hss = (k / (s * s)) * (r - (k + 1.0) * Sz);
  const double Hks = (-r + Sz + k * Szu) / s;
  const double det = Hkk * Hss - Hks * Hks;  // information = -H, covariance = inverse
  const double var_k = -Hss / det, var_s = -Hkk / det;
  w.shape_se = std::sqrt(std::max(var_k, 0.0));
  w.scale_se = std::sqrt(std::max(var_s, 0.0));
  const double z = normal_quantile(0.5 * (1.0 + confidence));
  // Wald on the log scale keeps both bounds positive.
  w.shape_wald_lo = k * std::exp(-z * w.shape_se / k);
  w.shape_wald_hi = k * std::exp(z * w.shape_se / k);
  w.scale_wald_lo = s * std::exp(-z * w.scale_se / s);
  w.scale_wald_hi = s * std::exp(z * w.scale_se / s);

  if (!likelihood_ratio) {
    w.shape_lr_lo = w.shape_lr_hi = w.scale_lr_lo = w.scale_lr_hi = std::nan("");
    return w;
  }
  // Likelihood-ratio intervals: 2 (l_max - l_profile) = z^2 (the chi-square(1) quantile).
  const double crit = 0.5 * z * z;
  auto prof_k = [&](double kk) { return weibull_log_likelihood(failures, censored, kk, weibull_scale_for_shape(failures, censored, kk)); };
  auto best_k_for_s = [&](double ss) {
    // d log L / dk = r/k + sum_f ln(x/s) - sum (x/s)^k ln(x/s): decreasing in k.
    double slf = 0.0;
    for (double x : failures) slf += std::log(x / ss);
    auto dk = [&](double lnk) {
      const double kk = std::exp(lnk);
      double sum = 0.0;
      for (double x : failures) sum += std::pow(x / ss, kk) * std::log(x / ss);
      for (double x : censored) sum += std::pow(x / ss, kk) * std::log(x / ss);
      return r / kk + slf - sum;
    };
    double a = std::log(1e-4), b = std::log(1e4);
    if (dk(a) < 0) return std::exp(a);
    if (dk(b) > 0) return std::exp(b);
    return std::exp(bisect(dk, a, b));
  };
  auto prof_s = [&](double ss) { return weibull_log_likelihood(failures, censored, best_k_for_s(ss), ss); };
  auto lr_bound = [&](const std::function<double(double)>& prof, double mle, double dir) {
    // Walk out geometrically until the profile drops by crit, then bisect.
    double step = 1.05, x = mle;
    for (int i = 0; i < 400; ++i) {
      const double nx = dir > 0 ? x * step : x / step;
      if (w.log_likelihood - prof(nx) > crit) {
        return bisect([&](double t) { return w.log_likelihood - prof(t) - crit; }, std::min(x, nx), std::max(x, nx));
      }
      x = nx;
      step = std::min(step * 1.2, 2.0);
    }
    return dir > 0 ? INFINITY : 0.0;
  };
  w.shape_lr_lo = lr_bound(prof_k, k, -1);
  w.shape_lr_hi = lr_bound(prof_k, k, +1);
  w.scale_lr_lo = lr_bound(prof_s, s, -1);
  w.scale_lr_hi = lr_bound(prof_s, s, +1);
  return w;
}

double kolmogorov_q(double lambda) {
  if (lambda < 0.2) return 1.0;  // the series converges slowly there; the tail is 1 to 1e-8
  double q = 0.0;
  for (int j = 1; j <= 100; ++j) {
    const double t = std::exp(-2.0 * j * j * lambda * lambda);
    q += (j % 2 ? 2.0 : -2.0) * t;
    if (t < 1e-17) break;
  }
  return std::clamp(q, 0.0, 1.0);
}

GoodnessOfFit goodness_of_fit(std::vector<double> x, double k, double s) {
  GoodnessOfFit g;
  std::sort(x.begin(), x.end());
  const std::size_t n = x.size();
  g.n = static_cast<int>(n);
  if (n == 0) return g;
  const double nd = static_cast<double>(n);
  double D = 0.0, S = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double F = weibull_cdf(x[i], k, s);
    const double di = static_cast<double>(i);
    D = std::max({D, (di + 1.0) / nd - F, F - di / nd});
    // Anderson-Darling: A2 = -n - (1/n) sum (2i - 1) [ln F(x_i) + ln(1 - F(x_(n+1-i)))].
    const double lnF = std::log(std::max(F, 1e-300));
    const double ln1mF = -std::pow(x[n - 1 - i] / s, k);  // ln(1 - F) exactly for Weibull
    S += (2.0 * di + 1.0) * (lnF + ln1mF);
  }
  g.ks_D = D;
  const double sn = std::sqrt(nd);
  g.ks_p = kolmogorov_q((sn + 0.12 + 0.11 / sn) * D);  // Stephens (1970)
  g.ad_A2 = -nd - S / nd;
  g.ad_A2_star = g.ad_A2 * (1.0 + 0.2 / sn);
  g.ad_reject_5 = g.ad_A2_star > g.ad_critical_5;
  return g;
}

std::vector<WeibullPlotRow> weibull_plot(const std::vector<double>& failures, const std::vector<double>& censored, double k,
                                         double s) {
  struct Item {
    double v;
    bool failed;
  };
  std::vector<Item> all;
  for (double x : failures) all.push_back({x, true});
  for (double x : censored) all.push_back({x, false});
  // Ties: a failure ranks before a censored value of the same size (it was observed to fail there).
  std::sort(all.begin(), all.end(), [](const Item& a, const Item& b) { return a.v < b.v || (a.v == b.v && a.failed && !b.failed); });
  const double n = static_cast<double>(all.size());
  std::vector<WeibullPlotRow> rows;
  double prev = 0.0;
  for (std::size_t i = 0; i < all.size(); ++i) {
    if (!all[i].failed) continue;
    // Johnson's adjusted rank: increment (n + 1 - previous) / (1 + items at or beyond this one).
    const double beyond = n - static_cast<double>(i);
    const double rank = prev + (n + 1.0 - prev) / (1.0 + beyond);
    prev = rank;
    WeibullPlotRow row;
    row.value = all[i].v;
    row.adjusted_rank = rank;
    row.median_rank = (rank - 0.3) / (n + 0.4);  // Bernard's approximation
    row.x = std::log(row.value);
    row.y = std::log(-std::log(1.0 - row.median_rank));
    row.fitted_F = weibull_cdf(row.value, k, s);
    row.fitted_y = k * (row.x - std::log(s));
    rows.push_back(row);
  }
  return rows;
}

}  // namespace bpmcal::calib
