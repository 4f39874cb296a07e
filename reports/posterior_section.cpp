#include "reports/posterior_section.hpp"

#include <algorithm>
#include <cmath>

#include "reports/number_format.hpp"

namespace bpmcal::reports {

namespace {

std::string fmt(double v, int sig = 4) { return std::isfinite(v) ? format_significant(v, sig) : std::string("–"); }
std::string pct(double v, int decimals = 1) { return std::isfinite(v) ? format_fixed(100.0 * v, decimals) : std::string("–"); }
std::string unit_or_dash(const std::string& u) { return u.empty() || u == "-" ? "–" : u; }

// A white-to-green scale for a share in [0, 1] (what a target tells about a parameter).
std::string share_style(double v) {
  if (!std::isfinite(v)) return "";
  const double a = std::clamp(v, 0.0, 1.0);
  char buf[40];
  std::snprintf(buf, sizeof buf, "background:#%02x%02x%02x", static_cast<int>(std::lround(255 + a * (0x1b - 255))),
                static_cast<int>(std::lround(255 + a * (0x9e - 255))), static_cast<int>(std::lround(255 + a * (0x77 - 255))));
  return buf;
}

void add_run(HtmlReport& r, const calib::PosteriorSection& p) {
  std::string text = "The posterior of the free parameters given the lab's targets and their standard errors: Gaussian-process "
                     "emulators of every relative target over all free parameters (each evaluation's own sampling error as "
                     "per-point noise), sequential design where the posterior was still uncertain, then an ensemble sampler "
                     "under a uniform prior on the ranges.";
  if (p.ran) {
    text += " " + std::to_string(p.samples) + " samples, acceptance rate " + fmt(p.acceptance_rate, 3) + ", largest R-hat " +
            fmt(p.max_r_hat, 4) + ", " + std::to_string(p.added_evaluations) + " evaluations added by the sequential design.";
  }
  r.paragraph(text);
  if (!p.ran) r.note("The posterior was not computed: " + (p.message.empty() ? std::string("no reason recorded") : p.message) + ".", "warning");
  else if (!p.message.empty()) r.note(p.message, "info");
  if (p.ran && std::isfinite(p.max_r_hat) && p.max_r_hat > 1.1 && p.message.find("R-hat") == std::string::npos)
    r.note("The largest R-hat, " + fmt(p.max_r_hat, 4) + ", is above 1.1: the chains have not mixed, and the intervals "
           "below may be too narrow or misplaced.", "warning");
  if (p.emulators.empty()) return;
  Table t;
  t.caption = "The emulators: leave-one-out predicted R² of each target's Gaussian process, over all its evaluations "
              "and over those not at a corner of the parameter box (leaving a corner out asks for an extrapolation "
              "beyond every other evaluation), and the part of each evaluation's noise that is independent between "
              "evaluations (fitted: with common random numbers the rest is an offset they share).";
  t.columns = {{"Target", "", false}, {"Evaluations", ""}, {"Predicted R²", ""}, {"Not at a corner", ""}, {"Predicted R² there", ""},
               {"Independent noise", "%"}};
  for (const auto& e : p.emulators) {
    t.rows.push_back({e.target, std::to_string(e.points), fmt(e.predicted_r2, 3), std::to_string(e.interior_points),
                      fmt(e.interior_predicted_r2, 3), pct(e.independent_noise_fraction, 0)});
    t.row_classes.push_back(std::isfinite(e.predicted_r2) && e.predicted_r2 >= 0.9 ? "" : "warning");
  }
  r.table(t);
}

void add_parameters(HtmlReport& r, const CampaignView& c) {
  const calib::PosteriorSection& p = c.posterior;
  if (p.parameters.empty()) return;
  Table t;
  t.caption = "Posterior marginals: median and 95 % interval (2.5 and 97.5 % quantiles), the interval's share of the range "
              "(in the coding's scale), and whether the data identify the parameter (an interval over most of its range: no).";
  t.columns = {{"Parameter", "", false}, {"Units", "", false}, {"Median", ""}, {"2.5 %", ""}, {"97.5 %", ""},
               {"Share of range", "%"}, {"Identified", "", false}};
  for (const auto& q : p.parameters) {
    t.rows.push_back({q.name, unit_or_dash(q.units), fmt(q.median), fmt(q.lower95), fmt(q.upper95), pct(q.prior_fraction, 0),
                      q.not_identified ? "no" : "yes"});
    t.row_classes.push_back(q.not_identified ? "warning" : "");
  }
  r.table(t);
  if (auto f = posterior_interval_figure(c)) {
    r.figure(*f, "Each parameter's 95 % interval (line) and median (marker) as a share of its calibration range, 0 at the "
                 "low end and 1 at the high end (log-scaled ranges in log). A line across most of the width: the data do not "
                 "fix the parameter.");
  } else {
    r.note("The intervals' figure is left out: no parameter of the posterior is one of the result's parameters.", "info");
  }
}

void add_directions(HtmlReport& r, const calib::PosteriorSection& p) {
  if (p.directions.empty()) return;
  Table t;
  t.caption = "What the data fix: combinations of the ln parameters (principal directions of the posterior), best known "
              "first, with the 95 % half-width of the combination and its share of what the ranges allow.";
  t.columns = {{"Combination", "", false}, {"95 % half-width", "%"}, {"Share of the ranges", "%"}, {"Identified", "", false}};
  for (const auto& d : p.directions) {
    t.rows.push_back({d.text, pct(d.relative_half_width95), pct(d.prior_fraction, 0), d.not_identified ? "no" : "yes"});
    t.row_classes.push_back(d.not_identified ? "warning" : "");
  }
  r.table(t);
}

// The named groups' best-known products (strength, stiffness) beside the lab's floor for each.
void add_combinations(HtmlReport& r, const calib::PosteriorSection& p) {
  if (p.combinations.empty()) return;
  Table t;
  t.caption = "The best-known product of each named group of parameters (the lead's exponent 1) with its 95 % interval, "
              "and the half-width the lab's own errors alone would leave (the emulators exact, no batch offset): more "
              "evaluations narrow a product towards that floor, only more lab rocks below it." +
              (std::isfinite(p.floor_max_r_hat) ? " The floor's own sampler: largest R-hat " + fmt(p.floor_max_r_hat, 4) + "." : std::string());
  t.columns = {{"Group", "", false}, {"Product, median and 95 % interval", "", false}, {"95 % half-width", "%"},
               {"Lab's floor", "%"}};
  for (const auto& c : p.combinations) t.rows.push_back({c.label, c.text, pct(c.relative_half_width95), pct(c.lab_floor_half_width95)});
  r.table(t);
}

void add_information(HtmlReport& r, const calib::PosteriorSection& p) {
  if (p.information_targets.empty() || p.variance_reduction.size() != p.information_targets.size()) return;
  Table t;
  t.caption = "What each target tells about each parameter: the share of the parameter's variance the target removes "
              "(0: nothing, 1: all), shaded white to green.";
  t.css_class = "heat";
  t.columns = {{"Target", "", false}};
  for (const auto& q : p.parameters) t.columns.push_back({q.name, ""});
  for (std::size_t i = 0; i < p.information_targets.size(); ++i) {
    std::vector<std::string> row = {p.information_targets[i]};
    std::vector<std::string> styles = {""};
    for (std::size_t j = 0; j < p.parameters.size(); ++j) {
      const double v = j < p.variance_reduction[i].size() ? p.variance_reduction[i][j] : std::nan("");
      row.push_back(fmt(v, 2));
      styles.push_back(share_style(v));
    }
    t.rows.push_back(row);
    t.cell_styles.push_back(styles);
  }
  r.table(t);
}

std::string quantity_text(const std::string& q) {
  if (q == "mean_strength") return "Mean strength";
  if (q == "weibull_modulus") return "Weibull modulus";
  if (q == "median_compression") return "Median compression at breakage";
  if (q == "specific_energy") return "Mean specific breakage energy";
  return q;
}

void add_prediction(HtmlReport& r, const calib::PredictionCheck& p) {
  r.subsection("Prediction on unseen rocks");
  if (!p.ran) {
    r.note("The prediction check did not run: " + (p.message.empty() ? std::string("no reason recorded") : p.message) + ".", "info");
    return;
  }
  r.paragraph("The calibrated material run on " + std::to_string(p.tests) + " rocks the calibration never used (seed " + p.seed +
              ": other poses, sizes and bond strengths of the same templates; " + std::to_string(p.broken) +
              " broke) and compared with the lab. Each difference (virtual / lab − 1) carries its standard error from both "
              "samples (delta method). Verdict by two one-sided tests at 5 % (Schuirmann 1987): passes when the difference "
              "± 1.645 standard errors lies inside the tolerance, fails when it lies wholly outside, undecided otherwise; "
              "'within' says whether the difference itself is inside the tolerance, the errors aside. "
              "Overall: " + p.verdict + ".");
  Table t;
  t.caption = "The prediction check: lab and virtual values with their standard errors, the difference with its own, the "
              "tolerance and the verdict (strengths in MPa, compression in %, energy in J/kg).";
  t.columns = {{"Quantity", "", false}, {"Lab", ""}, {"± se", ""}, {"Rocks", ""}, {"Virtual", ""}, {"± se", ""},
               {"Rocks", ""}, {"Difference", "%"}, {"± se", "%"}, {"Tolerance", "%"}, {"Within", "", false},
               {"Verdict", "", false}};
  for (const auto& c : p.comparisons) {
    const double f = c.units == "Pa" ? 1e-6 : c.quantity == "median_compression" ? 100.0 : 1.0;
    std::string verdict = c.verdict;
    if (c.verdict == "undecided" && c.lab_limited) verdict += ": the lab's own error is too large, more lab rocks";
    else if (c.verdict == "undecided" && c.virtual_rocks_to_decide > 0)
      verdict += ": " + std::to_string(c.virtual_rocks_to_decide) + " virtual rocks would decide";
    t.rows.push_back({quantity_text(c.quantity), fmt(c.lab * f), fmt(c.lab_se * f, 2), std::to_string(c.lab_n), fmt(c.virtual_value * f),
                      fmt(c.virtual_se * f, 2), std::to_string(c.virtual_n), pct(c.difference), pct(c.difference_se),
                      pct(c.tolerance, 0), c.within ? "yes" : "no", verdict});
    t.row_classes.push_back(c.verdict == "fails" ? "error" : c.verdict == "undecided" ? "warning" : "");
  }
  r.table(t);
}

}  // namespace

double range_share(const CampaignParameter& p, double v) { return 0.5 * (coded_of(p, v) + 1.0); }

std::optional<Figure> posterior_interval_figure(const CampaignView& c) {
  const auto& ps = c.posterior.parameters;
  std::vector<std::pair<const calib::PosteriorParameter*, const CampaignParameter*>> rows;
  for (const auto& q : ps)
    if (const CampaignParameter* p = c.parameter(q.name); p && p->high > p->low) rows.emplace_back(&q, p);
  if (rows.empty()) return std::nullopt;
  const double n = static_cast<double>(rows.size());
  Figure f("Posterior 95 % intervals within the ranges", {"Share of the range (–)", ScaleKind::linear, -0.05, 1.05},
           {"Parameter (named above its line; row)", ScaleKind::linear, 0.4, n + 0.6});
  f.legend(LegendPosition::hidden);
  std::vector<double> mx, my;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const double y = n - static_cast<double>(i);
    const double lo = std::clamp(range_share(*rows[i].second, rows[i].first->lower95), 0.0, 1.0);
    const double hi = std::clamp(range_share(*rows[i].second, rows[i].first->upper95), 0.0, 1.0);
    f.line(rows[i].first->name + " 95 %", {lo, hi}, {y, y}, {.colour = "#0072b2", .line_width_px = 5.0});
    mx.push_back(std::clamp(range_share(*rows[i].second, rows[i].first->median), 0.0, 1.0));
    my.push_back(y);
    f.annotate(0.0, y + 0.3, rows[i].first->name);
  }
  f.scatter("median", mx, my, {.colour = "#d55e00", .marker = Marker::diamond, .marker_size_px = 5.0});
  return f.size(640, 80 + 44 * n);
}

void add_posterior_section(HtmlReport& r, const CampaignView& c) {
  if (!c.posterior.present && !c.prediction.present) return;
  r.section("Posterior and prediction");
  if (c.posterior.present) {
    add_run(r, c.posterior);
    add_parameters(r, c);
    add_directions(r, c.posterior);
    add_combinations(r, c.posterior);
    add_information(r, c.posterior);
  } else {
    r.note("The campaign carries no posterior (calibration.json written before the posterior stage).", "info");
  }
  if (c.prediction.present) add_prediction(r, c.prediction);
}

}  // namespace bpmcal::reports
