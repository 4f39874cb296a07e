#include "reports/comparison_section.hpp"

#include <algorithm>
#include <cmath>

#include "reports/colour.hpp"
#include "reports/number_format.hpp"

namespace bpmcal::reports {
namespace {

const std::string kMeasured = series_colour(0), kSimulated = series_colour(1);

std::string fmt(double v, int sig = 4) { return format_significant(v, sig); }

struct Side {
  const DatasetView* data;
  std::string who, colour;
};

std::vector<double> broken_strengths(const DatasetView& d) {
  std::vector<double> v;
  for (const auto& s : d.specimens) {
    if (s.broken && std::isfinite(s.strength_MPa)) v.push_back(s.strength_MPa);
  }
  std::sort(v.begin(), v.end());
  return v;
}

std::vector<double> log_space(double lo, double hi, int n) {
  std::vector<double> v;
  for (int k = 0; k < n; ++k) v.push_back(lo * std::pow(hi / lo, k / double(n - 1)));
  return v;
}

void add_weibull(Figure& f, const DatasetView& d, const std::string& who, const std::string& colour,
                 Marker marker, double lo, double hi) {
  const WeibullView& w = d.weibull;
  if (d.has_weibull && w.modulus > 0 && w.scale_MPa > 0) {
    std::vector<double> s = log_space(lo, hi, 60), F;
    for (double x : s) F.push_back(-std::expm1(-std::pow(x / w.scale_MPa, w.modulus)));
    f.line(who + " fit: m = " + fmt(w.modulus, 3) + ", σ0 = " + fmt(w.scale_MPa, 4) + " MPa", s, F,
           {.colour = colour, .line_width_px = 2.0});
  }
  f.scatter(who + " (n = " + std::to_string(w.plot_F.size()) + ")", w.plot_strength_MPa, w.plot_F,
            {.colour = colour, .marker = marker, .marker_size_px = 3.6, .opacity = 0.8});
}

}  // namespace

double two_sample_ks(const DatasetView& a, const DatasetView& b) {
  const std::vector<double> x = broken_strengths(a), y = broken_strengths(b);
  if (x.empty() || y.empty()) return std::nan("");
  // Walk both sorted samples; the supremum is attained at a sample value.
  std::size_t i = 0, j = 0;
  double d = 0;
  while (i < x.size() && j < y.size()) {
    const double v = std::min(x[i], y[j]);
    while (i < x.size() && x[i] <= v) ++i;
    while (j < y.size() && y[j] <= v) ++j;
    d = std::max(d, std::abs(double(i) / x.size() - double(j) / y.size()));
  }
  return d;
}

Figure comparison_weibull_figure(const DatasetView& m, const DatasetView& s) {
  double lo = HUGE_VAL, hi = -HUGE_VAL, Flo = 0.5, Fhi = 0.5;
  for (const DatasetView* d : {&m, &s}) {
    for (double v : d->weibull.plot_strength_MPa) {
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
    for (double F : d->weibull.plot_F) {
      Flo = std::min(Flo, F);
      Fhi = std::max(Fhi, F);
    }
  }
  const Ticks ends = weibull_ticks(Flo, Fhi, 0.0);
  Figure f("Weibull plot: measured and simulated", {"Hiramatsu–Oka strength σ (MPa)", ScaleKind::log10},
           {"Failure probability F (%)", ScaleKind::weibull, ends.lo, ends.hi});
  if (lo > hi) return f;
  add_weibull(f, m, "measured", kMeasured, Marker::circle, lo / 1.1, hi * 1.1);
  add_weibull(f, s, "simulated", kSimulated, Marker::square, lo / 1.1, hi * 1.1);
  return f;
}

Figure comparison_cdf_figure(const DatasetView& m, const DatasetView& s) {
  Figure f("Empirical distribution of strength", {"Hiramatsu–Oka strength σ (MPa)", ScaleKind::linear},
           {"Fraction of broken rocks F (–)", ScaleKind::linear, 0.0, 1.0});
  for (const Side& side : {Side{&m, "measured", kMeasured}, Side{&s, "simulated", kSimulated}}) {
    const DatasetView* d = side.data;
    const std::string& who = side.who;
    const std::string& colour = side.colour;
    const std::vector<double> v = broken_strengths(*d);
    if (v.empty()) continue;
    std::vector<double> x = {v.front()}, y = {0.0};
    for (std::size_t i = 0; i < v.size(); ++i) {
      x.push_back(v[i]);
      y.push_back(double(i + 1) / v.size());
    }
    f.steps(std::string(who) + " (n = " + std::to_string(v.size()) + ")", x, y, {.colour = colour, .line_width_px = 2.0});
  }
  return f;
}

Figure comparison_histogram_figure(const DatasetView& m, const DatasetView& s) {
  Figure f("Strength histograms: measured and simulated", {"Hiramatsu–Oka strength σ (MPa)", ScaleKind::linear},
           {"Density (1/MPa)", ScaleKind::linear, 0.0, std::nullopt});
  const std::vector<double> a = broken_strengths(m), b = broken_strengths(s);
  if (a.empty() && b.empty()) return f;
  double lo = HUGE_VAL, hi = -HUGE_VAL;
  for (const auto* v : {&a, &b}) {
    if (v->empty()) continue;
    lo = std::min(lo, v->front());
    hi = std::max(hi, v->back());
  }
  // About sqrt(n) bins of the larger sample at nice edges, shared by both.
  const int target = std::clamp(static_cast<int>(std::lround(std::sqrt(double(std::max(a.size(), b.size()))))), 5, 20);
  std::vector<double> edges = linear_ticks(lo, hi, target).values;
  if (edges.size() < 2) edges = {lo - 0.5, hi + 0.5};
  for (const Side& side : {Side{&m, "measured", kMeasured}, Side{&s, "simulated", kSimulated}}) {
    const std::vector<double>& v = side.data == &m ? a : b;
    if (v.empty()) continue;
    std::vector<double> density(edges.size() - 1, 0.0);
    for (double x : v) {
      auto it = std::upper_bound(edges.begin(), edges.end(), x);
      std::size_t bin = static_cast<std::size_t>(std::max<std::ptrdiff_t>(1, it - edges.begin())) - 1;
      bin = std::min(bin, density.size() - 1);  // the last edge belongs to the last bin
      density[bin] += 1.0 / (double(v.size()) * (edges[bin + 1] - edges[bin]));
    }
    f.histogram(side.who + " (n = " + std::to_string(v.size()) + ")", edges, density, {.colour = side.colour, .opacity = 0.45});
  }
  return f;
}

Figure comparison_curves_figure(const DatasetView& m, const DatasetView& s, int per_set) {
  Figure f("Force–displacement: measured and simulated",
           {"Displacement δ (mm)", ScaleKind::linear, 0.0, std::nullopt}, {"Force F (N)", ScaleKind::linear, 0.0, std::nullopt});
  for (const Side& side : {Side{&m, "measured", kMeasured}, Side{&s, "simulated", kSimulated}}) {
    const DatasetView* d = side.data;
    const std::string& who = side.who;
    const std::string& colour = side.colour;
    std::vector<const CurveView*> sorted;
    for (const auto& c : d->curves) {
      if (!c.force_N.empty()) sorted.push_back(&c);
    }
    std::sort(sorted.begin(), sorted.end(), [](const CurveView* a, const CurveView* b) {
      return a->peak_force_N != b->peak_force_N ? a->peak_force_N < b->peak_force_N : a->id < b->id;
    });
    const std::size_t n = std::min<std::size_t>(sorted.size(), static_cast<std::size_t>(std::max(1, per_set)));
    for (std::size_t k = 0; k < n; ++k) {
      const CurveView& c = *sorted[n == 1 ? 0 : k * (sorted.size() - 1) / (n - 1)];
      // One legend entry per set: the first curve carries the label.
      f.line(k == 0 ? std::string(who) : std::string(), c.displacement_mm, c.force_N,
             {.colour = colour, .line_width_px = 1.3, .dash = who == "simulated" ? "5 2" : ""});
    }
  }
  return f;
}

void add_comparison_section(HtmlReport& r, const DatasetView& m, const DatasetView& s) {
  r.section("Measured against simulated: " + m.name + " / " + s.name);
  r.paragraph("Both data sets go through the same detection, checks and statistics; calibration "
              "makes them statistically indistinguishable.");
  Table t;
  t.caption = "Strength statistics of the broken rocks, measured and simulated.";
  t.columns = {{"Quantity", "", false}, {"Measured", "", true}, {"Simulated", "", true}, {"Unit", "", false}};
  auto row = [&](const std::string& q, double a, double b, const std::string& unit, int sig = 4) {
    t.rows.push_back({q, fmt(a, sig), fmt(b, sig), unit});
  };
  auto count = [](const DatasetView& d) {
    return static_cast<double>(std::count_if(d.specimens.begin(), d.specimens.end(), [](const SpecimenView& x) { return x.broken; }));
  };
  row("Rocks tested", static_cast<double>(m.specimens.size()), static_cast<double>(s.specimens.size()), "–");
  row("Broken", count(m), count(s), "–");
  if (m.has_statistics && s.has_statistics) {
    row("Mean strength", m.mean_MPa, s.mean_MPa, "MPa");
    row("Standard deviation", m.sd_MPa, s.sd_MPa, "MPa", 3);
    row("Median", m.median_MPa, s.median_MPa, "MPa");
  }
  if (m.has_weibull && s.has_weibull) {
    row("Weibull modulus m", m.weibull.modulus, s.weibull.modulus, "–", 3);
    row("Weibull scale σ0", m.weibull.scale_MPa, s.weibull.scale_MPa, "MPa");
  }
  if (m.has_force_vs_height && s.has_force_vs_height) {
    row("Size-effect exponent b in Fc ∝ D^b", m.force_vs_height.exponent, s.force_vs_height.exponent, "–", 3);
  }
  const double ks = two_sample_ks(m, s);
  if (std::isfinite(ks)) t.rows.push_back({"Two-sample KS distance of strength", fmt(ks, 3), "", "–"});
  r.table(t);
  const Figure wf = comparison_weibull_figure(m, s), cf = comparison_cdf_figure(m, s);
  r.figures({&wf, &cf}, {"Both strength samples on Weibull paper with their censored maximum-likelihood fits.",
                         "Empirical distribution functions of strength; the two-sample Kolmogorov–Smirnov "
                         "distance is their largest vertical gap."});
  const Figure hf = comparison_histogram_figure(m, s), cv = comparison_curves_figure(m, s);
  r.figures({&hf, &cv}, {"Strength histograms on common bins, each normalised to unit area.",
                         "Force–displacement curves spread over the range of critical forces: measured solid, simulated dashed."});
}

}  // namespace bpmcal::reports
