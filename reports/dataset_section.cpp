#include "reports/dataset_section.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "reports/colour.hpp"
#include "calibration/labdata/weibull_fit.hpp"
#include "reports/number_format.hpp"

namespace bpmcal::reports {
namespace {

const std::string kBlue = series_colour(0), kOrange = series_colour(1), kGreen = series_colour(2);

std::string fmt(double v, int sig = 4) { return format_significant(v, sig); }

std::vector<double> log_space(double lo, double hi, int n) {
  std::vector<double> v;
  for (int k = 0; k < n; ++k) v.push_back(lo * std::pow(hi / lo, k / double(n - 1)));
  return v;
}

std::pair<double, double> strength_range(const DatasetView& d) {
  double lo = HUGE_VAL, hi = -HUGE_VAL;
  for (const auto& s : d.specimens) {
    if (s.broken && std::isfinite(s.strength_MPa) && s.strength_MPa > 0) {
      lo = std::min(lo, s.strength_MPa);
      hi = std::max(hi, s.strength_MPa);
    }
  }
  return {lo, hi};
}

int count_broken(const DatasetView& d) {
  return static_cast<int>(std::count_if(d.specimens.begin(), d.specimens.end(),
                                        [](const SpecimenView& s) { return s.broken; }));
}

}  // namespace

Figure weibull_figure(const DatasetView& d) {
  const WeibullView& w = d.weibull;
  Figure f("Weibull plot of strength", {"Hiramatsu–Oka strength σ (MPa)", ScaleKind::log10},
           {"Failure probability F (%)", ScaleKind::weibull});
  if (!w.plot_F.empty()) {
    // The probability range of the points, not of the band (whose tails run towards 0 and 1).
    const auto [lo, hi] = std::minmax_element(w.plot_F.begin(), w.plot_F.end());
    const Ticks ends = weibull_ticks(*lo, *hi, 0.0);
    f = Figure(f.title(), {"Hiramatsu–Oka strength σ (MPa)", ScaleKind::log10},
               {"Failure probability F (%)", ScaleKind::weibull, ends.lo, ends.hi});
  }
  if (d.has_weibull && w.modulus > 0 && w.scale_MPa > 0) {
    auto [lo, hi] = strength_range(d);
    if (!(lo <= hi)) lo = hi = w.scale_MPa;
    const std::vector<double> s = log_space(lo / 1.25, hi * 1.2, 80);
    const double z = calib::normal_quantile(0.5 + 0.5 * w.confidence);
    std::vector<double> F, F_lo, F_hi;
    for (double x : s) {
      // y = m (ln s - ln s0); Var y by the delta method on (m, ln s0).
      const double u = std::log(x) - std::log(w.scale_MPa);
      const double y = w.modulus * u;
      const double var = u * u * w.var_m + w.modulus * w.modulus * w.var_ln_s0 -
                         2.0 * w.modulus * u * w.cov_m_ln_s0;
      const double half = z * std::sqrt(std::max(var, 0.0));
      auto to_F = [](double yy) { return -std::expm1(-std::exp(yy)); };
      F.push_back(to_F(y));
      F_lo.push_back(to_F(y - half));
      F_hi.push_back(to_F(y + half));
    }
    f.band(format_fixed(100 * w.confidence, 1) + " % confidence band", s, F_lo, F_hi,
           {.colour = kBlue, .opacity = 0.18});
    f.line("ML fit: m = " + fmt(w.modulus, 3) + ", σ0 = " + fmt(w.scale_MPa, 4) + " MPa", s, F,
           {.colour = kBlue, .line_width_px = 2.0});
    f.hline(1.0 - std::exp(-1.0), "", {.colour = "#999999", .line_width_px = 1.0, .dash = "3 3"});
  }
  f.scatter("broken rocks (n = " + std::to_string(w.plot_F.size()) + ")", w.plot_strength_MPa, w.plot_F,
            {.colour = kOrange, .marker_size_px = 3.6, .opacity = 0.85});
  return f;
}

Figure strength_histogram(const DatasetView& d) {
  std::vector<double> values;
  for (const auto& s : d.specimens) {
    if (s.broken && std::isfinite(s.strength_MPa)) values.push_back(s.strength_MPa);
  }
  Figure f("Strength distribution", {"Hiramatsu–Oka strength σ (MPa)", ScaleKind::linear},
           {"Number of rocks (–)", ScaleKind::linear});
  if (values.empty()) return f;
  const auto [lo_it, hi_it] = std::minmax_element(values.begin(), values.end());
  // About sqrt(n) bins at nice edges (Sturges would give 8 for 116 rocks; sqrt gives 11).
  const int target = std::clamp(static_cast<int>(std::lround(std::sqrt(double(values.size())))), 5, 20);
  const Ticks edges_t = linear_ticks(*lo_it, *hi_it, target);
  std::vector<double> edges = edges_t.values;
  if (edges.size() < 2) edges = {*lo_it - 0.5, *hi_it + 0.5};
  std::vector<double> counts(edges.size() - 1, 0.0);
  for (double v : values) {
    auto it = std::upper_bound(edges.begin(), edges.end(), v);
    std::size_t bin = static_cast<std::size_t>(std::max<std::ptrdiff_t>(1, it - edges.begin())) - 1;
    bin = std::min(bin, counts.size() - 1);  // the last edge belongs to the last bin
    counts[bin] += 1;
  }
  f.histogram("broken rocks (n = " + std::to_string(values.size()) + ")", edges, counts,
              {.colour = kBlue, .opacity = 0.55});
  const WeibullView& w = d.weibull;
  if (d.has_weibull && w.modulus > 0) {
    // Fitted density scaled to counts: n * bin width * pdf.
    const double width = edges[1] - edges[0];
    std::vector<double> xs, ys;
    for (int k = 0; k <= 120; ++k) {
      const double x = edges.front() + (edges.back() - edges.front()) * k / 120.0;
      if (x <= 0) continue;
      const double r = x / w.scale_MPa;
      const double pdf = w.modulus / w.scale_MPa * std::pow(r, w.modulus - 1) * std::exp(-std::pow(r, w.modulus));
      xs.push_back(x);
      ys.push_back(values.size() * width * pdf);
    }
    f.line("Weibull fit (scaled)", xs, ys, {.colour = kOrange, .line_width_px = 2.2});
  }
  if (d.has_statistics) f.vline(d.mean_MPa, "mean " + fmt(d.mean_MPa, 4) + " MPa", {.colour = "#444444", .line_width_px = 1.4});
  return f;
}

Figure force_vs_size_figure(const DatasetView& d, bool against_mass) {
  const std::string x_label = against_mass ? "Mass m (g)" : "Height D (mm)";
  Figure f(against_mass ? "Critical force against mass" : "Critical force against height",
           {x_label, ScaleKind::log10}, {"Critical force Fc (N)", ScaleKind::log10});
  std::vector<double> xb, yb, xu, yu;
  for (const auto& s : d.specimens) {
    const double x = against_mass ? s.mass_g : s.height_mm;
    if (!std::isfinite(x) || !std::isfinite(s.critical_force_N)) continue;
    (s.broken ? xb : xu).push_back(x);
    (s.broken ? yb : yu).push_back(s.critical_force_N);
  }
  const PowerLawView& p = against_mass ? d.force_vs_mass : d.force_vs_height;
  const bool has_fit = against_mass ? d.has_force_vs_mass : d.has_force_vs_height;
  if (has_fit && !xb.empty()) {
    const auto [lo, hi] = std::minmax_element(xb.begin(), xb.end());
    const std::vector<double> xs = log_space(*lo, *hi, 40);
    std::vector<double> ys;
    for (double x : xs) ys.push_back(p.coefficient * std::pow(x, p.exponent));
    const std::string var = against_mass ? "m" : "D";
    f.line("fit Fc = " + fmt(p.coefficient, 3) + "·" + var + "^" + fmt(p.exponent, 3) + " (r = " + fmt(p.r, 2) + ")",
           xs, ys, {.colour = kBlue, .line_width_px = 2.2});
    if (!against_mass && d.has_statistics && d.mean_MPa > 0) {
      // Constant strength (no size effect): Fc = sigma pi D^2 / 2.8, thesis Eq. 19 inverted.
      std::vector<double> yc;
      for (double x : xs) yc.push_back(d.mean_MPa * 1e6 * std::numbers::pi * (x * 1e-3) * (x * 1e-3) / 2.8);
      f.line("constant strength " + fmt(d.mean_MPa, 4) + " MPa", xs, yc,
             {.colour = "#777777", .line_width_px = 1.4, .dash = "6 4"});
    }
  }
  f.scatter("broken", xb, yb, {.colour = kOrange, .marker_size_px = 3.6, .opacity = 0.85});
  if (!xu.empty()) {
    f.scatter("unbroken at the limit (max. force)", xu, yu,
              {.colour = kGreen, .marker = Marker::triangle, .marker_size_px = 4.2, .hollow = true});
  }
  return f;
}

Figure curves_figure(const DatasetView& d, int max_curves) {
  Figure f("Force–displacement curves", {"Displacement δ (mm)", ScaleKind::linear, 0.0, std::nullopt},
           {"Force F (N)", ScaleKind::linear, 0.0, std::nullopt});
  // An even spread over the range of peak forces: sort, then take equally spaced ranks.
  std::vector<const CurveView*> sorted;
  for (const auto& c : d.curves) {
    if (!c.force_N.empty()) sorted.push_back(&c);
  }
  std::sort(sorted.begin(), sorted.end(), [](const CurveView* a, const CurveView* b) {
    return a->peak_force_N != b->peak_force_N ? a->peak_force_N < b->peak_force_N : a->id < b->id;
  });
  const std::size_t n = std::min<std::size_t>(sorted.size(), static_cast<std::size_t>(std::max(1, max_curves)));
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t idx = n == 1 ? 0 : k * (sorted.size() - 1) / (n - 1);
    const CurveView& c = *sorted[idx];
    const std::string colour = series_colour(static_cast<int>(k));
    f.line(c.id, c.displacement_mm, c.force_N, {.colour = colour, .line_width_px = 1.3});
    if (std::isfinite(c.peak_displacement_mm)) {
      f.scatter("", {c.peak_displacement_mm}, {c.peak_force_N},
                {.colour = colour, .marker = Marker::circle, .marker_size_px = 4.5, .hollow = true});
    }
  }
  return f;
}

namespace {

// What the data set is, said once at the top of its section; "" for lab data.
std::string kind_note(const DatasetView& d) {
  switch (d.kind) {
    case DatasetKind::lab: return "";
    case DatasetKind::reconstruction:
      return "This data set is a synthetic reconstruction: its curves were generated" +
             (d.generator_command.empty() ? std::string() : " (" + d.generator_command + ")") +
             " to honour what the thesis states about its tests, which it publishes only as a summary; it is not a "
             "record of real rocks.";
    case DatasetKind::synthetic:
      return "This data set is synthetic (generated, not measured" + (d.provenance.empty() ? std::string() : ": " + d.provenance) +
             "); it is not a record of real rocks.";
    case DatasetKind::virtual_tests:
      return "This data set is virtual: bonded-particle simulations of the single particle breakage test" +
             (d.provenance.empty() ? std::string() : " (" + d.provenance + ")") +
             ", written in the lab format. Its specimens are clusters of bonded spheres, not rocks.";
  }
  return "";
}

// What makes the curves' shape, by the kind of data set.
std::string curves_origin(const DatasetView& d) {
  switch (d.kind) {
    case DatasetKind::reconstruction:
      return " The steps are the generator's model of the thesis's manually pumped rig (one per pump stroke); small "
             "drops before the peak are its modelled local crumbling.";
    case DatasetKind::virtual_tests:
      return " The top plate of the virtual press moves " +
             (d.plate_programme.empty() ? std::string("as its programme says") : "at " + d.plate_programme) +
             ", so the curves have no pump steps; drops before the peak are bonds breaking.";
    case DatasetKind::synthetic: return "";
    case DatasetKind::lab: return d.rig.empty() ? std::string() : " Rig: " + d.rig + ".";
  }
  return "";
}

bool any_peak(const DatasetView& d) {
  return std::any_of(d.curves.begin(), d.curves.end(), [](const CurveView& c) { return std::isfinite(c.peak_displacement_mm); });
}

void add_strength_figures(HtmlReport& r, const DatasetView& d) {
  const int broken = count_broken(d);
  if (broken == 0) {
    r.note("No rock broke: the Weibull plot and the strength histogram have nothing to show — figures left out.", "info");
    return;
  }
  const Figure wf = weibull_figure(d), hf = strength_histogram(d);
  const bool fit = d.has_weibull && d.weibull.modulus > 0 && d.weibull.scale_MPa > 0;
  const std::string hist_cap = fit ? "Histogram of strength with the fitted Weibull density scaled to the counts."
                                   : "Histogram of strength over the broken rocks.";
  if (d.weibull.plot_F.empty()) {
    r.figure(hf, hist_cap);
    return;
  }
  const std::string weibull_cap =
      fit ? "Weibull probability plot: a two-parameter Weibull sample falls on a straight line of slope m. Points: broken "
            "rocks at censoring-adjusted median ranks; line: maximum-likelihood fit with the unbroken rocks right-censored; "
            "band: pointwise confidence band (delta method). The dotted line marks F = 63.2 %, where σ = σ0."
          : "Weibull probability plot of the broken rocks at censoring-adjusted median ranks (no Weibull fit).";
  r.figures({&wf, &hf}, {weibull_cap, hist_cap});
}

void add_size_figures(HtmlReport& r, const DatasetView& d) {
  bool heights = false, masses = false;
  for (const auto& s : d.specimens) {
    heights = heights || (std::isfinite(s.height_mm) && s.height_mm > 0 && s.critical_force_N > 0);
    masses = masses || (std::isfinite(s.mass_g) && s.mass_g > 0 && s.critical_force_N > 0);
  }
  const Figure fh = force_vs_size_figure(d, false), fm = force_vs_size_figure(d, true);
  const bool constant_line = d.has_force_vs_height && d.has_statistics && d.mean_MPa > 0;
  const std::string cap_h = std::string("Critical force against height (thesis Figure 40)") +
                            (d.has_force_vs_height ? " with the log–log power-law fit." : ".") +
                            (constant_line ? " A size-independent strength would follow the dashed line Fc ∝ D²." : "");
  const std::string cap_m = std::string("Critical force against mass (thesis Figure 41)") +
                            (d.has_force_vs_mass ? " with the log–log power-law fit." : ".");
  if (heights && masses) r.figures({&fh, &fm}, {cap_h, cap_m});
  else if (heights) r.figure(fh, cap_h);
  else if (masses) r.figure(fm, cap_m);
  if (!masses) r.note("No rock has a mass: critical force against mass has nothing to show — figure left out.", "info");
  if (!heights) r.note("No rock has a height: critical force against height has nothing to show — figure left out.", "info");
}

void add_dataset_figures(HtmlReport& r, const DatasetView& d) {
  add_strength_figures(r, d);
  add_size_figures(r, d);
  const bool curves = std::any_of(d.curves.begin(), d.curves.end(), [](const CurveView& c) { return !c.force_N.empty(); });
  if (!curves) {
    r.note("No record has a force–displacement curve — figure left out.", "info");
    return;
  }
  const Figure cf = curves_figure(d);
  r.figure(cf, std::string("A selection of force–displacement curves spread over the range of critical forces") +
                   (any_peak(d) ? "; open circles mark the detected main breakage." : ".") + curves_origin(d));
}

}  // namespace

void add_dataset_sections(HtmlReport& r, const DatasetView& d) {
  r.section("Data set: " + d.name);
  std::string intro = d.description;
  if (!d.rock.empty()) intro += (intro.empty() ? "" : " ") + std::string("Rock: ") + d.rock + ".";
  if (const std::string k = kind_note(d); !k.empty()) r.note(k, d.kind == DatasetKind::virtual_tests ? "info" : "warning");
  if (!intro.empty()) r.paragraph(intro);
  const int n = static_cast<int>(d.specimens.size());
  const int broken = count_broken(d);
  r.paragraph(std::to_string(n) + (d.kind == DatasetKind::virtual_tests ? " virtual" : "") +
              " single particle breakage tests; " + std::to_string(broken) +
              " broke, " + std::to_string(n - broken) + " stayed unbroken at " +
              format_fixed(100 * d.compression_limit, 1) +
              " % compression and are kept as right-censored in the Weibull fit. Strength is "
              "Hiramatsu–Oka's σ = 2.8 Fc / (π D²) with D the plate gap at " +
              format_fixed(d.contact_threshold_N, 1) + " N (thesis Eq. 19).");

  Table t;
  t.caption = "Strength statistics over the broken rocks.";
  t.columns = {{"Quantity", "", false}, {"Value", "", true}, {"Unit", "", false}};
  t.rows = {{"Tests", std::to_string(n), "–"},
            {"Broken / unbroken", std::to_string(broken) + " / " + std::to_string(n - broken), "–"}};
  if (d.has_statistics) {
    t.rows.push_back({"Mean strength", fmt(d.mean_MPa, 4), "MPa"});
    t.rows.push_back({"Standard deviation", fmt(d.sd_MPa, 3), "MPa"});
    t.rows.push_back({"Median", fmt(d.median_MPa, 4), "MPa"});
    t.rows.push_back({"10 % / 90 % quantile", fmt(d.q10_MPa, 3) + " / " + fmt(d.q90_MPa, 3), "MPa"});
  } else {
    r.note("Strength statistics, the Weibull fit and the size-effect fits were not available for "
           "this data set; only the measured values are shown.", "warning");
  }
  if (d.has_weibull) {
    const WeibullView& w = d.weibull;
    const std::string ci = format_fixed(100 * w.confidence, 1) + " %";
    t.rows.push_back({"Weibull modulus m [" + ci + " interval]",
                      fmt(w.modulus, 3) + " [" + fmt(w.modulus_lo, 3) + ", " + fmt(w.modulus_hi, 3) + "]", "–"});
    t.rows.push_back({"Weibull scale σ0 [" + ci + " interval]",
                      fmt(w.scale_MPa, 4) + " [" + fmt(w.scale_lo_MPa, 4) + ", " + fmt(w.scale_hi_MPa, 4) + "]", "MPa"});
    if (w.ks_p >= 0) t.rows.push_back({"Kolmogorov–Smirnov D (p)", fmt(w.ks_statistic, 3) + " (" + fmt(w.ks_p, 2) + ")", "–"});
    if (w.ad_statistic >= 0) {
      std::string v = fmt(w.ad_statistic, 3);
      if (w.ad_critical_5 > 0) {
        v += std::string(w.ad_statistic > w.ad_critical_5 ? " > " : " < ") + fmt(w.ad_critical_5, 3) +
             (w.ad_statistic > w.ad_critical_5 ? ": Weibull rejected at 5 %" : ": not rejected at 5 %");
      }
      t.rows.push_back({"Anderson–Darling A²*", v, "–"});
    }
  }
  if (d.has_force_vs_height) {
    t.rows.push_back({"Size-effect exponent b in Fc ∝ D^b", fmt(d.force_vs_height.exponent, 3) + " (r = " + fmt(d.force_vs_height.r, 2) + ")", "–"});
  }
  if (d.has_force_vs_mass) {
    t.rows.push_back({"Size-effect exponent b in Fc ∝ m^b", fmt(d.force_vs_mass.exponent, 3) + " (r = " + fmt(d.force_vs_mass.r, 2) + ")", "–"});
  }
  r.table(t);

  add_dataset_figures(r, d);

  r.subsection("Data checks");
  if (d.findings.empty()) {
    r.paragraph("The checks found nothing to report.");
  } else {
    Table ft;
    ft.caption = "Findings of the data checks (errors make a record unusable; warnings and notes keep it).";
    ft.columns = {{"Severity", "", false}, {"Record", "", false}, {"Where", "", false}, {"Finding", "", false}};
    for (const auto& fnd : d.findings) {
      ft.rows.push_back({fnd.severity, fnd.record, fnd.where, fnd.message});
      ft.row_classes.push_back(fnd.severity == "error" ? "error" : fnd.severity == "warning" ? "warning" : "");
    }
    r.table(ft);
  }
}

}  // namespace bpmcal::reports
