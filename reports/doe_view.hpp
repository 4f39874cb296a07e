#pragma once
// DoeView: what the report shows of a design-of-experiments analysis of one response, filled from
// the doe/ library's analysis (doe_adapter.hpp) or by hand in tests.
#include <optional>
#include <string>
#include <vector>

#include "reports/marching_squares.hpp"

namespace bpmcal::reports {

struct EffectView {
  std::string term;          // "A", "AB", "A^2"
  double effect = 0;         // response units: mean at + minus mean at - (2 x coefficient); NaN
                             // for terms of non-two-level models
  double standardised = 0;   // signed Pareto value on DoeView::basis (effect / PSE, or t)
  double half_normal_q = 0;  // half-normal score of |effect| (Daniel 1959); NaN: not plotted
};

// Mean response at each level of one factor (main-effect plot).
struct MainEffectView {
  std::string factor;
  std::vector<double> levels;  // coded
  std::vector<double> means;
};

// Mean response at the levels of factor a, one line per level of factor b (interaction plot).
struct InteractionView {
  std::string factor_a, factor_b;
  std::vector<double> levels_a;
  std::vector<double> levels_b;
  std::vector<std::vector<double>> means;  // means[j][i]: at b = levels_b[j], a = levels_a[i]
};

// A fitted second-order surface over two factors (the others held at a stated value), sampled on a
// grid in coded units, with the stationary point or optimum.
struct SurfaceView {
  std::string factor_x, factor_y;
  std::string held;             // "other factors at 0 (coded)"
  Grid2D grid;
  std::optional<double> opt_x, opt_y, opt_value;
  std::string nature;           // "maximum", "minimum", "saddle point", "ridge"
  double r2 = 0, r2_adj = 0, r2_pred = 0;
};

struct FactorView {
  std::string letter, name, units;  // "A", "kn_bond", "Pa"
  double low = -1, high = 1;        // natural values at coded -1 / +1
  std::string scale;                // "linear", "log"
};

struct DoeView {
  std::string title;         // "Screening of bond parameters"
  std::string response;      // "mean strength"
  std::string unit;          // "MPa"
  std::string design;        // "2^(5-1) resolution V, 16 runs"
  std::string source;        // file read
  int runs = 0;
  std::vector<FactorView> factors;
  std::vector<EffectView> effects;
  bool has_lenth = false;
  double pse = 0, me = 0, sme = 0, alpha = 0.05;  // Lenth 1989, in response units
  // The Pareto chart's scale and its two reference lines on that scale: Lenth's ME / PSE and
  // SME / PSE for unreplicated two-level designs, or t(1 - alpha/2, df) and its Bonferroni
  // version when the residual has degrees of freedom.
  std::string basis = "|effect| / PSE";
  double ref_individual = 0, ref_simultaneous = 0;
  std::string ref_individual_label = "ME", ref_simultaneous_label = "SME";
  std::vector<MainEffectView> main_effects;
  std::vector<InteractionView> interactions;
  std::optional<SurfaceView> surface;
  // Candidate terms the design cannot separate from estimated ones: term -> "AB (+1)". Only
  // main effects and two-factor interactions are listed; higher-order ones are counted.
  std::vector<std::pair<std::string, std::string>> aliases;
  int higher_order_aliases = 0;
  std::vector<std::string> notes;  // warnings from the analysis
};

}  // namespace bpmcal::reports
