#include "reports/doe_adapter.hpp"

#include <algorithm>
#include <cmath>

#include "doe/factor.hpp"
#include "doe/special_functions.hpp"
#include "doe/two_level.hpp"
#include "reports/number_format.hpp"

namespace bpmcal::reports {
namespace {

std::string design_text(const doe::Design& d) {
  std::string s;
  if (d.kind == "full") s = "2^" + std::to_string(d.k) + " full factorial";
  else if (d.kind == "fractional" && d.relation) {
    const int p = static_cast<int>(std::lround(std::log2(static_cast<double>(d.relation->words.size()) + 1.0)));
    s = "2^(" + std::to_string(d.k) + "−" + std::to_string(p) + ") fractional factorial, resolution " +
        doe::roman(doe::resolution(*d.relation));
  } else if (d.kind == "fractional") s = "two-level fractional factorial";
  else if (d.kind == "pb") s = "Plackett–Burman";
  else if (d.kind == "ccd") s = "central composite";
  else if (d.kind == "bbd") s = "Box–Behnken";
  else if (d.kind == "lhs") s = "Latin hypercube";
  else if (d.kind == "general") s = "general full factorial";
  else s = d.kind;
  return s + ", " + std::to_string(d.k) + " factors";
}


// One view per analysed factor, named from `factors` where given; none when `factors` is empty.
std::vector<FactorView> factor_views(int k, const std::vector<doe::Factor>& factors) {
  std::vector<FactorView> out;
  for (int j = 0; j < k; ++j) {
    FactorView f;
    f.letter = std::string(1, doe::factor_letter(j));
    if (static_cast<std::size_t>(j) < factors.size()) {
      const doe::Factor& src = factors[static_cast<std::size_t>(j)];
      f.name = src.name;
      f.units = src.units;
      f.low = src.low;
      f.high = src.high;
      f.scale = doe::scale_name(src.scale);
    }
    out.push_back(f);
  }
  if (factors.empty()) out.clear();
  return out;
}

// The Pareto chart: effects on the scale the analysis ordered by, with its reference lines.
void add_effects(const doe::AnalysisResult& a, double alpha, DoeView& v) {
  const std::string& basis = a.pareto_basis;
  v.basis = basis == "lenth_t" ? "effect / PSE" : basis == "t" ? "t" : "coefficient";
  std::vector<double> half_q(a.effects.size(), std::nan(""));
  for (const auto& h : a.half_normal) {
    for (std::size_t i = 0; i < a.effects.size(); ++i) {
      if (a.effects[i].term == h.term) half_q[i] = h.quantile;
    }
  }
  for (std::size_t i = 0; i < a.effects.size(); ++i) {
    const doe::EffectRow& r = a.effects[i];
    if (r.term == "1") continue;
    const double std_value = basis == "lenth_t" ? r.lenth_t : basis == "t" ? r.t : r.coef;
    if (!std::isfinite(std_value)) continue;
    v.effects.push_back({r.term, r.effect, std_value, half_q[i]});
  }
  if (a.lenth && a.lenth->pse > 0) {
    v.has_lenth = true;
    v.pse = a.lenth->pse;
    v.me = a.lenth->me;
    v.sme = a.lenth->sme;
    v.alpha = a.lenth->alpha;
  }
  if (basis == "lenth_t" && v.has_lenth) {
    v.ref_individual = v.me / v.pse;
    v.ref_simultaneous = v.sme / v.pse;
  } else if (basis == "t" && a.fit.df_error > 0) {
    // Individual t(1 - alpha/2, df); simultaneous by Bonferroni over the m tested terms.
    const double m = std::max<double>(1.0, static_cast<double>(v.effects.size()));
    v.ref_individual = doe::t_quantile(1 - alpha / 2, a.fit.df_error);
    v.ref_simultaneous = doe::t_quantile(1 - alpha / (2 * m), a.fit.df_error);
    v.ref_individual_label = "t crit";
    v.ref_simultaneous_label = "Bonferroni";
  }
}

// The aliases of each main effect and two-factor interaction; higher orders only counted.
void add_aliases(const doe::AnalysisResult& a, DoeView& v) {
  for (const auto& al : a.fit.aliased) {
    // Term order = number of factor letters (labels are letters, with ^n for powers).
    const auto order = std::count_if(al.term.begin(), al.term.end(), [](char c) { return c >= 'A' && c <= 'Z'; });
    if (order > 2) {
      ++v.higher_order_aliases;
      continue;
    }
    std::string s;
    for (std::size_t k = 0; k < al.aliases.size(); ++k) {
      const double c = al.aliases[k].second;
      s += (k ? ", " : "") + al.aliases[k].first + " (" + (c > 0 ? "+" : "") + format_significant(c, 3) + ")";
    }
    v.aliases.emplace_back(al.term, s);
  }
}

// The interactions the Pareto order ranks highest (at most four plots).
std::vector<InteractionView> interaction_views(const doe::AnalysisResult& a, const std::vector<EffectView>& effects) {
  std::vector<InteractionView> out;
  std::vector<const doe::InteractionMeans*> inter;
  for (const auto& im : a.interactions) inter.push_back(&im);
  auto strength = [&](const doe::InteractionMeans& im) {
    for (const auto& e : effects) {
      if (e.term == im.factor_a + im.factor_b) return std::abs(e.standardised);
    }
    return 0.0;
  };
  std::stable_sort(inter.begin(), inter.end(), [&](auto* x, auto* y) { return strength(*x) > strength(*y); });
  for (std::size_t k = 0; k < inter.size() && k < 4; ++k) {
    const doe::InteractionMeans& im = *inter[k];
    InteractionView iv{im.factor_a, im.factor_b, im.levels_a, im.levels_b, {}};
    for (std::size_t jb = 0; jb < im.levels_b.size(); ++jb) {
      std::vector<double> line;
      for (std::size_t ia = 0; ia < im.levels_a.size(); ++ia) line.push_back(im.means[ia][jb]);
      iv.means.push_back(line);
    }
    out.push_back(std::move(iv));
  }
  return out;
}

// The two factors with the largest standardised main effects, in factor order.
std::pair<int, int> surface_axes(int k, const std::vector<EffectView>& effects) {
  std::vector<std::pair<double, int>> rank;
  for (int j = 0; j < k; ++j) {
    const std::string letter(1, doe::factor_letter(j));
    double s = 0;
    for (const auto& e : effects) {
      if (e.term == letter) s = std::abs(e.standardised);
    }
    rank.push_back({-s, j});
  }
  std::sort(rank.begin(), rank.end());
  int jx = rank[0].second, jy = rank[1].second;
  if (jx > jy) std::swap(jx, jy);
  return {jx, jy};
}

// Response surface over the two strongest factors (a.k >= 2); a note when its stationary point
// lies outside the plotted region.
void add_surface(const doe::AnalysisResult& a, const doe::Design& design, DoeView& v) {
  const auto [jx, jy] = surface_axes(a.k, v.effects);
  SurfaceView s;
  s.factor_x = std::string(1, doe::factor_letter(jx));
  s.factor_y = std::string(1, doe::factor_letter(jy));
  // Other factors: at the stationary point when the model has one inside the region (so the
  // plotted slice passes through it), else at their centre.
  Eigen::VectorXd x = Eigen::VectorXd::Zero(a.k);
  const bool through_stationary = a.canonical && a.canonical->stationary.size() == a.k && a.canonical->inside_region;
  if (through_stationary) x = a.canonical->stationary;
  if (a.k > 2) s.held = through_stationary ? "other factors at the stationary point" : "other factors at their centre, coded 0";
  // The design's coded extent along the two axes (beyond +-1 for circumscribed CCDs).
  const double ex = std::max(1.0, design.coded.col(jx).cwiseAbs().maxCoeff());
  const double ey = std::max(1.0, design.coded.col(jy).cwiseAbs().maxCoeff());
  const int n = 41;
  for (int i = 0; i < n; ++i) s.grid.x.push_back(-ex + 2 * ex * i / (n - 1));
  for (int i = 0; i < n; ++i) s.grid.y.push_back(-ey + 2 * ey * i / (n - 1));
  for (double yv : s.grid.y) {
    for (double xv : s.grid.x) {
      x(jx) = xv;
      x(jy) = yv;
      s.grid.z.push_back(a.fit.predict(x));
    }
  }
  if (a.canonical && a.canonical->stationary.size() == a.k) {
    const auto& c = *a.canonical;
    s.nature = "stationary point (" + c.nature + ")";
    s.opt_x = c.stationary(jx);
    s.opt_y = c.stationary(jy);
    s.opt_value = c.predicted;
    if (std::abs(*s.opt_x) > ex || std::abs(*s.opt_y) > ey) {
      v.notes.push_back("The stationary point (" + c.nature + ") lies outside the plotted region.");
      s.opt_x.reset();
      s.opt_y.reset();
    }
  } else {
    // No second-order model: mark the best predicted point of the plotted region.
    const auto best = std::max_element(s.grid.z.begin(), s.grid.z.end()) - s.grid.z.begin();
    s.opt_x = s.grid.x[static_cast<std::size_t>(best) % s.grid.x.size()];
    s.opt_y = s.grid.y[static_cast<std::size_t>(best) / s.grid.x.size()];
    s.opt_value = s.grid.z[static_cast<std::size_t>(best)];
    s.nature = "largest predicted response";
  }
  s.r2 = a.fit.r2;
  s.r2_adj = a.fit.r2_adj;
  s.r2_pred = a.fit.r2_pred;
  if (s.grid.valid()) v.surface = std::move(s);
}

}  // namespace

DoeView doe_view(const doe::AnalysisResult& a, const doe::Design& design, const std::vector<doe::Factor>& factors,
                 const std::string& unit, double alpha) {
  DoeView v;
  v.response = a.response;
  v.title = a.response;
  v.unit = unit;
  v.runs = a.runs;
  v.design = design_text(design);
  v.alpha = alpha;
  v.factors = factor_views(a.k, factors);
  add_effects(a, alpha, v);
  add_aliases(a, v);
  for (const auto& m : a.main_effects) v.main_effects.push_back({m.factor, m.levels, m.means});
  v.interactions = interaction_views(a, v.effects);
  if (a.k >= 2) add_surface(a, design, v);
  return v;
}

}  // namespace bpmcal::reports
