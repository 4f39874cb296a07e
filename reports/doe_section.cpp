#include "reports/doe_section.hpp"

#include <algorithm>
#include <cmath>

#include "reports/colour.hpp"
#include "reports/number_format.hpp"

namespace bpmcal::reports {
namespace {

std::string fmt(double v, int sig = 4) { return format_significant(v, sig); }

// Coded-level axes run a little beyond -1..+1 so that markers at the levels are not cut in half.
constexpr double kCodedPad = 1.15;

std::string response_label(const DoeView& d) {
  std::string s = d.response.empty() ? "Response" : d.response;
  if (!s.empty()) s[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(s[0])));
  return s + " (" + (d.unit.empty() ? "–" : d.unit) + ")";
}

std::vector<EffectView> by_magnitude(const DoeView& d) {
  std::vector<EffectView> e = d.effects;
  std::stable_sort(e.begin(), e.end(), [](const EffectView& a, const EffectView& b) {
    return std::abs(a.standardised) > std::abs(b.standardised);
  });
  return e;
}

std::string factor_title(const DoeView& d, const std::string& letter) {
  for (const auto& f : d.factors) {
    if (f.letter == letter && !f.name.empty() && f.name != letter) return letter + ": " + f.name;
  }
  return letter;
}

}  // namespace

BarChart pareto_chart(const DoeView& d) {
  // Bars on the standardised scale (effect / PSE, or t); the margins are quantiles on it.
  BarChart b("Pareto chart of standardised effects", d.basis + " (standardised effect, –)");
  const bool refs = d.ref_individual > 0;
  for (const auto& e : by_magnitude(d)) {
    const double v = std::abs(e.standardised);
    const bool active = refs && v > d.ref_individual;
    const bool strong = refs && d.ref_simultaneous > 0 && v > d.ref_simultaneous;
    b.bar(e.term + (e.standardised < 0 ? " (−)" : " (+)"), v,
          strong ? "#b2182b" : active ? series_colour(1) : series_colour(0));
  }
  if (refs) {
    b.reference(d.ref_individual, d.ref_individual_label, {.colour = "#444444", .line_width_px = 1.5, .dash = "6 4"});
  }
  if (d.ref_simultaneous > 0) {
    b.reference(d.ref_simultaneous, d.ref_simultaneous_label, {.colour = "#b2182b", .line_width_px = 1.5, .dash = "2 3"});
  }
  return b;
}

Figure half_normal_figure(const DoeView& d) {
  Figure f("Half-normal plot of effects", {"Half-normal quantile (–)", ScaleKind::linear, 0.0, std::nullopt},
           {"|Effect| (" + (d.unit.empty() ? std::string("–") : d.unit) + ")", ScaleKind::linear, 0.0, std::nullopt});
  std::vector<double> q, a, qa, aa;
  double qmax = 0;
  for (const auto& e : d.effects) {
    if (!std::isfinite(e.half_normal_q) || !std::isfinite(e.effect)) continue;
    const bool active = d.has_lenth && std::abs(e.effect) > d.me;
    (active ? qa : q).push_back(e.half_normal_q);
    (active ? aa : a).push_back(std::abs(e.effect));
    qmax = std::max(qmax, e.half_normal_q);
  }
  if (d.has_lenth && d.pse > 0) {
    // Inert effects scatter about |effect| = PSE x q: the line through the origin with slope PSE.
    f.line("PSE · q (inert effects)", {0.0, qmax * 1.05}, {0.0, d.pse * qmax * 1.05},
           {.colour = "#777777", .line_width_px = 1.4, .dash = "6 4"});
    f.hline(d.me, "ME = " + fmt(d.me, 3), {.colour = "#444444", .line_width_px = 1.2, .dash = "2 3"});
  }
  f.scatter("inert", q, a, {.colour = series_colour(0), .marker_size_px = 4});
  if (!qa.empty()) f.scatter("active (|effect| > ME)", qa, aa, {.colour = series_colour(1), .marker_size_px = 4.5});
  for (const auto& e : d.effects) {
    if (!std::isfinite(e.half_normal_q) || !std::isfinite(e.effect)) continue;
    if (!d.has_lenth || std::abs(e.effect) > d.me) f.annotate(e.half_normal_q, std::abs(e.effect), e.term);
  }
  return f;
}

Figure main_effects_figure(const DoeView& d) {
  Figure f("Main effects (mean response at each level)",
           {"Factor level (coded)", ScaleKind::linear, -kCodedPad, kCodedPad}, {response_label(d)});
  double grand = 0;
  int count = 0;
  for (std::size_t k = 0; k < d.main_effects.size(); ++k) {
    const auto& m = d.main_effects[k];
    f.line(factor_title(d, m.factor), m.levels, m.means,
           {.colour = series_colour(static_cast<int>(k)), .line_width_px = 2.0, .marker = Marker::circle,
            .marker_size_px = 4});
    for (double v : m.means) {
      grand += v;
      ++count;
    }
  }
  if (count > 0) f.hline(grand / count, "", {.colour = "#999999", .line_width_px = 1.0, .dash = "3 3"});
  return f;
}

Figure interaction_figure(const DoeView& d, const InteractionView& in) {
  double lo = -1, hi = 1;
  for (double v : in.levels_a) {
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  const double pad = (kCodedPad - 1.0) * (hi - lo) / 2.0;
  Figure f("Interaction " + in.factor_a + " × " + in.factor_b,
           {factor_title(d, in.factor_a) + " (coded)", ScaleKind::linear, lo - pad, hi + pad}, {response_label(d)});
  for (std::size_t j = 0; j < in.levels_b.size() && j < in.means.size(); ++j) {
    f.line(in.factor_b + " = " + fmt(in.levels_b[j], 3), in.levels_a, in.means[j],
           {.colour = series_colour(static_cast<int>(j) * 2), .line_width_px = 2.0,
            .dash = j == 0 ? "" : "7 4", .marker = j == 0 ? Marker::circle : Marker::square,
            .marker_size_px = 4});
  }
  return f.size(460, 340);
}

Figure surface_figure(const DoeView& d) {
  const SurfaceView& s = *d.surface;
  Figure f("Fitted response surface", {factor_title(d, s.factor_x) + " (coded)"},
           {factor_title(d, s.factor_y) + " (coded)"});
  f.contour(s.grid, {.levels = 10, .colour_label = response_label(d)});
  if (s.opt_x && s.opt_y) {
    f.scatter(s.nature.empty() ? "optimum" : s.nature, {*s.opt_x}, {*s.opt_y},
              {.colour = "#ffffff", .marker = Marker::star, .marker_size_px = 7});
  }
  return f.size(640, 480);
}

void add_doe_sections(HtmlReport& r, const DoeView& d) {
  r.section("Design of experiments: " + (d.title.empty() ? d.response : d.title));
  std::string intro = "Response: " + d.response + (d.unit.empty() ? "" : " (" + d.unit + ")") + ".";
  if (!d.design.empty()) intro += " Design: " + d.design + ".";
  if (d.runs > 0) intro += " " + std::to_string(d.runs) + " runs.";
  r.paragraph(intro);
  for (const auto& n : d.notes) r.note(n, "warning");
  if (!d.aliases.empty() || d.higher_order_aliases > 0) {
    if (!d.aliases.empty()) {
      Table at;
      at.caption = "Terms the design cannot separate: each is estimated together with (aliased with) the "
                   "listed model terms, with the coefficient of the combination.";
      at.columns = {{"Term", "", false}, {"Aliased with", "", false}};
      for (const auto& [term, with] : d.aliases) at.rows.push_back({term, with});
      r.table(at);
    }
    if (d.higher_order_aliases > 0) {
      r.paragraph(std::to_string(d.higher_order_aliases) +
                  " interactions of three or more factors are aliased as well and are not listed.");
    }
  }

  if (!d.factors.empty()) {
    Table ft;
    ft.caption = "Factors and their coding.";
    ft.columns = {{"Factor", "", false}, {"Name", "", false}, {"Low (coded −1)", "", true},
                  {"High (coded +1)", "", true}, {"Units", "", false}, {"Scale", "", false}};
    for (const auto& f : d.factors) {
      ft.rows.push_back({f.letter, f.name, fmt(f.low, 4), fmt(f.high, 4), f.units, f.scale});
    }
    r.table(ft);
  }

  if (!d.effects.empty()) {
    Table t;
    t.caption = "Effects in Pareto order" + std::string(d.has_lenth ? " with Lenth's pseudo standard error (PSE = " +
                fmt(d.pse, 3) + " " + d.unit + ", ME = " + fmt(d.me, 3) + ", SME = " + fmt(d.sme, 3) +
                ", α = " + fmt(d.alpha, 2) + ")." : ".");
    t.columns = {{"Term", "", false}, {"Effect", d.unit, true}, {d.basis, "–", true}, {"Verdict", "", false}};
    for (const auto& e : by_magnitude(d)) {
      const double a = std::abs(e.standardised);
      const std::string verdict = d.ref_individual <= 0 ? ""
                                  : d.ref_simultaneous > 0 && a > d.ref_simultaneous ? "active (beyond " + d.ref_simultaneous_label + ")"
                                  : a > d.ref_individual ? "likely active (beyond " + d.ref_individual_label + ")"
                                                         : "inert";
      t.rows.push_back({e.term, std::isfinite(e.effect) ? fmt(e.effect, 4) : "–", fmt(e.standardised, 3), verdict});
    }
    r.table(t);
    const BarChart pc = pareto_chart(d);
    const std::string pareto_caption =
        d.has_lenth ? "Pareto chart: bars are |effect| / PSE, longest first, with the sign of each effect; "
                      "effects beyond Lenth's margin of error ME are likely active, beyond the simultaneous "
                      "margin SME active with family-wise confidence (Lenth 1989)."
                    : "Pareto chart: bars are |" + d.basis + "|, longest first, with the sign of each term; the "
                      "lines are the individual and the Bonferroni-simultaneous critical values at α = " + fmt(d.alpha, 2) + ".";
    if (d.has_lenth) {
      const Figure hn = half_normal_figure(d);
      r.figures({&pc, &hn}, {pareto_caption,
                             "Half-normal plot (Daniel 1959): inert effects lie near the dashed line through the "
                             "origin; active ones stand above it."});
    } else {
      r.figure(pc, pareto_caption);
    }
  }
  if (!d.main_effects.empty()) {
    const Figure me = main_effects_figure(d);
    r.figure(me, "Main effects: mean response at each coded level of each factor; the dotted line is "
                 "the grand mean. A steep line is a strong effect.");
  }
  if (!d.interactions.empty()) {
    std::vector<Figure> figs;
    for (const auto& in : d.interactions) figs.push_back(interaction_figure(d, in));
    std::vector<const Plot*> ptrs;
    std::vector<std::string> caps;
    for (const auto& f : figs) {
      ptrs.push_back(&f);
      caps.push_back(f.title() + ": non-parallel lines mean the effect of one factor depends on the other.");
    }
    r.figures(ptrs, caps);
  }
  if (d.surface && (d.surface->grid.nearly_constant() || !d.surface->grid.valid())) {
    r.note("The fitted response surface over " + d.surface->factor_x + " and " + d.surface->factor_y +
               " is flat (the model has no effect of them): figure left out.", "info");
  } else if (d.surface) {
    const SurfaceView& s = *d.surface;
    const Figure sf = surface_figure(d);
    std::string cap = "Second-order response surface over " + s.factor_x + " and " + s.factor_y +
                      (s.held.empty() ? "" : " (" + s.held + ")") + "; R² = " + fmt(s.r2, 3) +
                      ", adjusted R² = " + fmt(s.r2_adj, 3) + ", predicted R² = " + fmt(s.r2_pred, 3) + ".";
    if (s.opt_x && s.opt_y) {
      cap += " Star: " + (s.nature.empty() ? std::string("optimum") : s.nature) + " at (" + fmt(*s.opt_x, 3) +
             ", " + fmt(*s.opt_y, 3) + ")" + (s.opt_value ? ", predicted " + fmt(*s.opt_value, 4) + " " + d.unit : "") + ".";
    }
    r.figure(sf, cap);
  }
}

}  // namespace bpmcal::reports
