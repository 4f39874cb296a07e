#include "doe/analysis.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <set>
#include <sstream>

#include "doe/design_error.hpp"
#include "doe/design_summary.hpp"
#include "doe/json_number.hpp"
#include "doe/text_table.hpp"

namespace bpmcal::doe {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

bool is_center_row(const Design& d, int i) {
  return d.point_type[static_cast<std::size_t>(i)] == PointType::center || d.coded.row(i).cwiseAbs().maxCoeff() == 0.0;
}

std::vector<double> distinct_levels(const Eigen::VectorXd& c) {
  std::set<long long> keys;
  for (int i = 0; i < c.size(); ++i) keys.insert(std::llround(c(i) * 1e9));
  std::vector<double> out;
  for (long long key : keys) out.push_back(static_cast<double>(key) * 1e-9);
  return out;
}

bool power_of_two(int n) { return n > 0 && (n & (n - 1)) == 0; }

}  // namespace

AnalysisResult analyze(const Design& d, const Eigen::VectorXd& y, const std::string& response, const AnalysisOptions& o) {
  AnalysisResult a;
  a.response = response;
  a.runs = d.runs();
  a.k = d.k;
  const int n = d.runs(), k = d.k;
  if (n < 2) throw DesignError("the design has fewer than 2 runs");

  std::vector<bool> center(static_cast<std::size_t>(n));
  int n_center = 0, n_factorial = 0;
  bool two_level = true;
  for (int i = 0; i < n; ++i) {
    center[static_cast<std::size_t>(i)] = is_center_row(d, i);
    if (center[static_cast<std::size_t>(i)]) { ++n_center; continue; }
    ++n_factorial;
    for (int j = 0; j < k; ++j)
      if (std::fabs(std::fabs(d.coded(i, j)) - 1.0) > 1e-9) two_level = false;
  }
  if (n_factorial == 0) two_level = false;
  a.two_level = two_level;

  std::vector<bool> square_ok(static_cast<std::size_t>(k));
  for (int j = 0; j < k; ++j) square_ok[static_cast<std::size_t>(j)] = distinct_levels(d.coded.col(j)).size() >= 3;

  ModelKind m = o.model;
  int max_order = o.max_order > 0 ? o.max_order : (k > 11 ? 4 : k);
  if (m == ModelKind::automatic) {
    if (two_level) {
      m = (d.kind == "pb" || !power_of_two(n_factorial)) ? ModelKind::linear : ModelKind::full;
    } else {
      // Second order where the runs allow it (with 2 spare degrees of freedom), else less.
      const int p_quad = 1 + k + k * (k - 1) / 2 + static_cast<int>(std::count(square_ok.begin(), square_ok.end(), true));
      const int p_int = 1 + k + k * (k - 1) / 2;
      m = n >= p_quad + 2 ? ModelKind::quadratic : n >= p_int + 2 ? ModelKind::interactions : ModelKind::linear;
    }
  }
  a.model = m;

  FitRequest req;
  req.coded = d.coded;
  req.y = y;
  req.block = d.block;
  req.terms = candidate_terms(k, m, square_ok, max_order);
  req.center = center;
  req.curvature = two_level && n_center > 0 && m != ModelKind::quadratic;
  a.fit = fit_linear_model(req);
  a.table = anova(a.fit, d.coded, d.block);

  // Effects table.
  std::vector<double> lenth_effects;
  std::vector<std::string> lenth_terms;
  for (std::size_t j = 0; j < a.fit.columns.size(); ++j) {
    const auto& c = a.fit.columns[j];
    if (c.kind != ColumnKind::term && c.kind != ColumnKind::curvature) continue;
    const auto jj = static_cast<Eigen::Index>(j);
    EffectRow r;
    r.term = c.label;
    r.coef = a.fit.beta(jj);
    r.se = a.fit.se(jj);
    r.t = a.fit.t(jj);
    r.p = a.fit.p(jj);
    r.effect = (two_level && c.kind == ColumnKind::term && is_product_term(c.term)) ? 2.0 * r.coef : kNaN;
    r.lenth_t = kNaN;
    if (!std::isnan(r.effect)) {
      lenth_effects.push_back(r.effect);
      lenth_terms.push_back(r.term);
    }
    a.effects.push_back(r);
  }
  if (two_level && lenth_effects.size() >= 3) {
    a.lenth = lenth(lenth_effects, o.alpha);
    a.half_normal = half_normal_points(lenth_terms, lenth_effects);
    for (auto& r : a.effects)
      if (!std::isnan(r.effect) && a.lenth->pse > 0) r.lenth_t = r.effect / a.lenth->pse;
  }
  a.pareto.resize(a.effects.size());
  std::iota(a.pareto.begin(), a.pareto.end(), 0);
  a.pareto_basis = a.fit.df_error > 0 ? "t" : (a.lenth ? "lenth_t" : "coef");
  auto score = [&](const EffectRow& r) {
    if (a.pareto_basis == "t") return std::fabs(r.t);
    if (a.pareto_basis == "lenth_t") return std::isnan(r.lenth_t) ? 0.0 : std::fabs(r.lenth_t);
    return std::fabs(r.coef);
  };
  std::stable_sort(a.pareto.begin(), a.pareto.end(), [&](std::size_t x, std::size_t z) { return score(a.effects[x]) > score(a.effects[z]); });

  // Plot data: means per level, and per pair of levels (centre points excluded from the
  // interaction means of two-level designs, as in the usual interaction plot).
  for (int j = 0; j < k; ++j) {
    LevelMeans lm;
    lm.factor = std::string(1, factor_letter(j));
    lm.levels = distinct_levels(d.coded.col(j));
    lm.means.assign(lm.levels.size(), 0.0);
    lm.counts.assign(lm.levels.size(), 0);
    for (int i = 0; i < n; ++i) {
      const auto it = std::lower_bound(lm.levels.begin(), lm.levels.end(), d.coded(i, j) - 1e-8);
      const auto l = static_cast<std::size_t>(it - lm.levels.begin());
      lm.means[l] += y(i);
      ++lm.counts[l];
    }
    for (std::size_t l = 0; l < lm.levels.size(); ++l) lm.means[l] /= lm.counts[l];
    a.main_effects.push_back(lm);
  }
  if (k <= 12) {
    for (int p = 0; p < k; ++p)
      for (int q = p + 1; q < k; ++q) {
        InteractionMeans im;
        im.factor_a = std::string(1, factor_letter(p));
        im.factor_b = std::string(1, factor_letter(q));
        std::vector<int> rows;
        for (int i = 0; i < n; ++i)
          if (!(two_level && center[static_cast<std::size_t>(i)])) rows.push_back(i);
        Eigen::VectorXd ca(static_cast<Eigen::Index>(rows.size())), cb(static_cast<Eigen::Index>(rows.size()));
        for (std::size_t r = 0; r < rows.size(); ++r) {
          ca(static_cast<Eigen::Index>(r)) = d.coded(rows[r], p);
          cb(static_cast<Eigen::Index>(r)) = d.coded(rows[r], q);
        }
        im.levels_a = distinct_levels(ca);
        im.levels_b = distinct_levels(cb);
        if (im.levels_a.size() > 7 || im.levels_b.size() > 7) continue;  // continuous factors (LHS): no plot
        std::vector<std::vector<double>> sum(im.levels_a.size(), std::vector<double>(im.levels_b.size(), 0.0));
        std::vector<std::vector<int>> cnt(im.levels_a.size(), std::vector<int>(im.levels_b.size(), 0));
        for (int i : rows) {
          const auto la = static_cast<std::size_t>(std::lower_bound(im.levels_a.begin(), im.levels_a.end(), d.coded(i, p) - 1e-8) - im.levels_a.begin());
          const auto lb = static_cast<std::size_t>(std::lower_bound(im.levels_b.begin(), im.levels_b.end(), d.coded(i, q) - 1e-8) - im.levels_b.begin());
          sum[la][lb] += y(i);
          ++cnt[la][lb];
        }
        im.means = sum;
        for (std::size_t x = 0; x < sum.size(); ++x)
          for (std::size_t z = 0; z < sum[x].size(); ++z) im.means[x][z] = cnt[x][z] ? sum[x][z] / cnt[x][z] : kNaN;
        a.interactions.push_back(im);
      }
  }
  if (m == ModelKind::quadratic) {
    double radius = d.coded.cwiseAbs().maxCoeff();
    a.canonical = canonical_analysis(a.fit, k, radius > 0 ? radius : 1.0);
  }
  return a;
}

namespace {

using nlohmann::ordered_json;

ordered_json vector_json(const Eigen::VectorXd& v) {
  return json_numbers(std::vector<double>(v.data(), v.data() + v.size()));
}

ordered_json coefficients_json(const AnalysisResult& a) {
  const auto& f = a.fit;
  auto rows = ordered_json::array();
  for (std::size_t j = 0; j < f.columns.size(); ++j) {
    const auto jj = static_cast<Eigen::Index>(j);
    const double effect = (a.two_level && f.columns[j].kind == ColumnKind::term && is_product_term(f.columns[j].term)) ? 2.0 * f.beta(jj) : kNaN;
    rows.push_back({{"term", f.columns[j].label},
                    {"effect", json_number(effect)},
                    {"coef", json_number(f.beta(jj))},
                    {"se", json_number(f.se(jj))},
                    {"t", json_number(f.t(jj))},
                    {"p", json_number(f.p(jj))}});
  }
  return rows;
}

ordered_json aliased_json(const LinearFit& f) {
  auto rows = ordered_json::array();
  for (const auto& al : f.aliased) {
    auto with = ordered_json::array();
    for (const auto& [t, c] : al.aliases) with.push_back({{"term", t}, {"coef", json_number(c)}});
    rows.push_back({{"term", al.term}, {"with", std::move(with)}});
  }
  return rows;
}

ordered_json anova_json(const Anova& table) {
  auto rows = ordered_json::array();
  for (const auto& r : table.rows) {
    rows.push_back({{"source", r.source},
                    {"ss", json_number(r.ss)},
                    {"df", r.df},
                    {"ms", json_number(r.ms)},
                    {"f", json_number(r.f)},
                    {"p", json_number(r.p)}});
  }
  return rows;
}

ordered_json lenth_json(const std::optional<LenthResult>& l) {
  if (!l) return nullptr;
  return {{"m", l->m},
          {"s0", json_number(l->s0)},
          {"pse", json_number(l->pse)},
          {"df", json_number(l->d)},
          {"alpha", json_number(l->alpha)},
          {"me", json_number(l->me)},
          {"sme", json_number(l->sme)}};
}

ordered_json pareto_json(const AnalysisResult& a) {
  auto rows = ordered_json::array();
  for (std::size_t i : a.pareto) {
    const auto& r = a.effects[i];
    const double s = a.pareto_basis == "t" ? r.t : a.pareto_basis == "lenth_t" ? r.lenth_t : r.coef;
    rows.push_back({{"term", r.term}, {"standardized", json_number(s)}});
  }
  return rows;
}

ordered_json main_effects_json(const std::vector<LevelMeans>& main_effects) {
  auto rows = ordered_json::array();
  for (const auto& m : main_effects) {
    rows.push_back({{"factor", m.factor},
                    {"levels", json_numbers(m.levels)},
                    {"means", json_numbers(m.means)},
                    {"counts", m.counts}});
  }
  return rows;
}

ordered_json interactions_json(const std::vector<InteractionMeans>& interactions) {
  auto rows = ordered_json::array();
  for (const auto& im : interactions) {
    auto means = ordered_json::array();
    for (const auto& row : im.means) means.push_back(json_numbers(row));
    rows.push_back({{"factor_a", im.factor_a},
                    {"factor_b", im.factor_b},
                    {"levels_a", json_numbers(im.levels_a)},
                    {"levels_b", json_numbers(im.levels_b)},
                    {"means", std::move(means)}});
  }
  return rows;
}

ordered_json response_surface_json(const AnalysisResult& a, const std::vector<Factor>& factors) {
  if (!a.canonical) return nullptr;
  const auto& c = *a.canonical;
  ordered_json j;
  j["stationary_coded"] = vector_json(c.stationary);
  if (factors.size() == static_cast<std::size_t>(a.k)) {
    Eigen::VectorXd nat(a.k);
    for (int i = 0; i < a.k; ++i) nat(i) = to_natural(factors[static_cast<std::size_t>(i)], c.stationary(i));
    j["stationary_natural"] = vector_json(nat);
  }
  j["predicted"] = json_number(c.predicted);
  j["nature"] = c.nature;
  j["inside_region"] = c.inside_region;
  j["eigenvalues"] = vector_json(c.eigenvalues);
  auto vectors = ordered_json::array();
  for (int i = 0; i < c.eigenvectors.cols(); ++i) vectors.push_back(vector_json(c.eigenvectors.col(i)));
  j["eigenvectors"] = std::move(vectors);
  return j;
}

std::string factor_display(const std::vector<Factor>& factors, int j) {
  std::string s(1, factor_letter(j));
  if (j < static_cast<int>(factors.size())) s += " = " + factors[static_cast<std::size_t>(j)].name;
  return s;
}

}  // namespace

nlohmann::ordered_json analysis_json(const AnalysisResult& a, const std::vector<Factor>& factors) {
  const auto& f = a.fit;
  ordered_json j;
  j["format"] = "bpmcal-doe-analysis-1";
  j["response"] = a.response;
  j["runs"] = a.runs;
  j["two_level"] = a.two_level;
  j["model"] = model_kind_name(a.model);
  j["factors"] = factors_json(factors);
  j["summary"] = {{"parameters", static_cast<int>(f.columns.size())},
                  {"df_error", f.df_error},
                  {"s", json_number(std::sqrt(f.mse))},
                  {"r2", json_number(f.r2)},
                  {"r2_adj", json_number(f.r2_adj)},
                  {"r2_pred", json_number(f.r2_pred)},
                  {"press", json_number(f.press)}};
  j["coefficients"] = coefficients_json(a);
  j["aliased"] = aliased_json(f);
  j["anova"] = anova_json(a.table);
  j["lenth"] = lenth_json(a.lenth);
  auto half_normal = ordered_json::array();
  for (const auto& h : a.half_normal) {
    half_normal.push_back({{"term", h.term}, {"abs_effect", json_number(h.abs_effect)}, {"quantile", json_number(h.quantile)}});
  }
  j["half_normal"] = std::move(half_normal);
  j["pareto_basis"] = a.pareto_basis;
  j["pareto"] = pareto_json(a);
  j["main_effects"] = main_effects_json(a.main_effects);
  j["interactions"] = interactions_json(a.interactions);
  j["response_surface"] = response_surface_json(a, factors);
  return j;
}

std::string format_analysis(const AnalysisResult& a, const std::vector<Factor>& factors) {
  std::ostringstream os;
  const auto& f = a.fit;
  os << "Response " << a.response << ", " << a.runs << " runs, model: " << model_kind_name(a.model)
     << (a.two_level ? " (two-level design)" : "") << "\n";
  os << "Factors:";
  for (int j = 0; j < a.k; ++j) os << (j ? ", " : " ") << factor_display(factors, j);
  os << "\n\n";
  os << (a.two_level ? "Effects and coefficients (coded units)\n" : "Coefficients (coded units)\n");
  std::vector<std::string> head = {"term"};
  if (a.two_level) head.push_back("effect");
  for (const char* h : {"coef", "se", "t", "p"}) head.emplace_back(h);
  if (a.lenth) head.emplace_back("effect/PSE");
  TextTable t(head);
  for (std::size_t j = 0; j < f.columns.size(); ++j) {
    if (f.columns[j].kind == ColumnKind::block) continue;
    const auto jj = static_cast<Eigen::Index>(j);
    std::vector<std::string> row = {f.columns[j].label == "1" ? "constant" : f.columns[j].label};
    double effect = kNaN, lt = kNaN;
    for (const auto& e : a.effects)
      if (e.term == f.columns[j].label) { effect = e.effect; lt = e.lenth_t; }
    if (a.two_level) row.push_back(fmt(effect));
    row.push_back(fmt(f.beta(jj)));
    row.push_back(fmt(f.se(jj)));
    row.push_back(fmt(f.t(jj), 4));
    row.push_back(fmt_p(f.p(jj)));
    if (a.lenth) row.push_back(fmt(lt, 4));
    t.add_row(row);
  }
  os << t.str();
  if (!f.aliased.empty()) {
    os << "\nNot estimable (aliased with terms above):";
    int shown = 0, hidden = 0;
    for (const auto& al : f.aliased) {
      int order = 0;
      for (char c : al.term) order += (c >= 'A' && c <= 'Z');
      if (order > 2 && a.two_level) { ++hidden; continue; }
      os << (shown++ % 6 ? "; " : "\n  ") << al.term << " =";
      if (al.aliases.empty()) os << " 0";
      for (const auto& [lab, c] : al.aliases) os << " " << (c < 0 ? "-" : "+") << (std::fabs(std::fabs(c) - 1.0) < 1e-9 ? "" : fmt(std::fabs(c), 4) + " ") << (lab == "1" ? "constant" : lab);
    }
    if (hidden) os << "\n  (and " << hidden << " higher-order interactions)";
    os << "\n";
  }
  os << "\nAnalysis of variance\n";
  TextTable an({"source", "SS", "df", "MS", "F", "p"});
  for (const auto& r : a.table.rows) an.add_row({r.source, fmt(r.ss), std::to_string(r.df), fmt(r.ms), fmt(r.f, 4), fmt_p(r.p)});
  os << an.str();
  auto pct = [](double v) { return std::isnan(v) ? std::string("n/a") : fmt(100 * v, 4) + "%"; };
  auto val = [](double v) { return std::isnan(v) ? std::string("n/a") : fmt(v); };
  os << "\nS = " << val(std::sqrt(f.mse)) << "   R-sq = " << pct(f.r2) << "   R-sq(adj) = " << pct(f.r2_adj)
     << "   R-sq(pred) = " << pct(f.r2_pred) << "   PRESS = " << val(f.press) << "\n";
  if (a.lenth) {
    os << "\nLenth (1989): PSE = " << fmt(a.lenth->pse) << ", ME = " << fmt(a.lenth->me) << ", SME = " << fmt(a.lenth->sme)
       << " (alpha = " << a.lenth->alpha << ", d = " << fmt(a.lenth->d, 4) << ", " << a.lenth->m << " effects)\n";
  }
  os << "\nPareto order (|" << (a.pareto_basis == "lenth_t" ? "effect/PSE" : a.pareto_basis) << "|):";
  for (std::size_t i = 0; i < a.pareto.size() && i < 15; ++i) os << " " << a.effects[a.pareto[i]].term;
  os << "\n";
  if (a.canonical) {
    const auto& c = *a.canonical;
    os << "\nStationary point (" << c.nature << (c.inside_region ? ", inside" : ", outside") << " the design region), predicted "
       << a.response << " = " << fmt(c.predicted) << "\n";
    TextTable st({"factor", "coded", "natural"});
    for (int j = 0; j < a.k; ++j) {
      std::string nat;
      if (static_cast<std::size_t>(j) < factors.size()) {
        nat = fmt(to_natural(factors[static_cast<std::size_t>(j)], c.stationary(j)));
        if (!factors[static_cast<std::size_t>(j)].units.empty()) nat += " " + factors[static_cast<std::size_t>(j)].units;
      }
      st.add_row({factor_display(factors, j), fmt(c.stationary(j)), nat});
    }
    os << st.str();
    os << "Eigenvalues of B:";
    for (int i = 0; i < c.eigenvalues.size(); ++i) os << " " << fmt(c.eigenvalues(i));
    os << "\n";
  }
  return os.str();
}

}  // namespace bpmcal::doe
