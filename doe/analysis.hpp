#pragma once
// One call that analyses a response of a design the way a statistician would start:
//   * two-level designs (all non-centre runs at +-1): effects (2 beta) and coefficients of
//     every product term the runs can estimate, lowest order first, the rest reported as
//     aliased; a curvature term when there are centre points; ANOVA with F and p when the
//     residual has degrees of freedom; Lenth's PSE, ME and SME, half-normal scores and the
//     Pareto order of standardised effects. Plackett-Burman and other non-regular designs get
//     the main-effects model (their interactions are partially aliased with main effects).
//   * designs with three or more levels (CCD, BBD, LHS, general factorials): the full
//     second-order model, ANOVA with lack of fit, R^2 / adjusted / predicted (PRESS), the
//     stationary point and canonical analysis.
//   * main-effect and two-factor interaction means (plot data) in both cases.
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "doe/anova.hpp"
#include "doe/design.hpp"
#include "doe/factor.hpp"
#include "doe/lenth.hpp"
#include "doe/linear_model.hpp"
#include "doe/response_surface.hpp"

namespace bpmcal::doe {

struct AnalysisOptions {
  ModelKind model = ModelKind::automatic;
  int max_order = 0;     // products of at most this many factors in the "full" model (0: k, at most 4 above 11 factors)
  double alpha = 0.05;   // for Lenth's margins
};

struct EffectRow {
  std::string term;
  double effect = 0;    // 2 beta for two-level terms, NaN otherwise
  double coef = 0, se = 0, t = 0, p = 0;
  double lenth_t = 0;   // effect / PSE (two-level), NaN otherwise
};

struct LevelMeans {
  std::string factor;
  std::vector<double> levels;  // coded
  std::vector<double> means;
  std::vector<int> counts;
};

struct InteractionMeans {
  std::string factor_a, factor_b;
  std::vector<double> levels_a, levels_b;  // coded
  std::vector<std::vector<double>> means;  // [ia][ib], NaN where no run
};

struct AnalysisResult {
  std::string response;
  int runs = 0, k = 0;
  bool two_level = false;
  ModelKind model = ModelKind::automatic;
  LinearFit fit;
  Anova table;
  std::vector<EffectRow> effects;     // model terms (and curvature), in model order
  std::vector<std::size_t> pareto;    // indices into effects, largest |standardised| first
  std::string pareto_basis;           // "t" or "lenth_t" or "coef"
  std::optional<LenthResult> lenth;
  std::vector<HalfNormalPoint> half_normal;
  std::vector<LevelMeans> main_effects;
  std::vector<InteractionMeans> interactions;
  std::optional<CanonicalAnalysis> canonical;
};

AnalysisResult analyze(const Design& d, const Eigen::VectorXd& y, const std::string& response, const AnalysisOptions& o);

// Stable keys: see doe/README.md.
nlohmann::ordered_json analysis_json(const AnalysisResult& a, const std::vector<Factor>& factors);
std::string format_analysis(const AnalysisResult& a, const std::vector<Factor>& factors);

}  // namespace bpmcal::doe
