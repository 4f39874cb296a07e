#pragma once
// What the posterior says, in the parameters' own units: marginals, correlations, the
// combinations of parameters the targets fix, what they leave open, and which target tells
// what about which parameter.
//
// Principal directions in log space: with x_j = ln theta_j (natural values), the covariance C of
// x over the samples has eigenvectors e (unit norm) and eigenvalues lambda. Along e the
// combination prod_j theta_j^(e_j) has a log standard deviation sqrt(lambda): the smallest
// eigenvalues are the products of powers the data fix (bond strength x radius multiplier^2.4,
// Potyondy & Cundall 2004, eq. 7's critical bond force), the largest the ones they leave to the
// prior. This is parameter_ridge.hpp's pairwise construction for any number of parameters,
// without its first-order assumption (quantiles of the projected samples, not a normal error).
// A direction or a parameter is "not identified" when its 95 % interval spans at least
// `unidentified_fraction` of the prior's (the prior: uniform on the coded box).
//
// What each target tells: at the posterior mode, with g_k = d mu_k / du (coded) and v_k the
// likelihood's variance (posterior_sampler.hpp), |g_kj| / sqrt(v_k) is target k's sensitivity
// to parameter j per coded unit, in its own standard deviations; and with the Fisher
// information F = P_0 + sum_k g_k g_k' / v_k (P_0 = 3 I, the precision of the uniform box prior
// as a Gaussian), 1 - [F^-1]_jj / [(F - g_k g_k' / v_k)^-1]_jj is the fraction of parameter j's
// variance that target k removes given the others (linearised: a guide, not the posterior).
#include <Eigen/Dense>
#include <cstdint>
#include <string>
#include <vector>

#include "calibration/calibrate/posterior_sampler.hpp"
#include "doe/factor.hpp"

namespace bpmcal::calib {

// The best-known product of powers of a named group of parameters (e.g. the bond strength with
// the radius multiplier and the shear-to-tensile ratio: Potyondy & Cundall 2004, eq. 7, puts the
// critical bond force at sigma_c (rm R)^2): of all exponent vectors e over the group's
// coordinates x_j (ln theta_j where the range is positive, theta_j itself where it starts at 0,
// as the strength spread does) whose product has the group's unit, the one whose sum e' x has the
// least posterior variance. "Has the group's unit": the exponents of the members that carry it
// (`unit_members`; the lead alone by default) sum to 1, w' e = 1, so the product scales as they
// do: sigma_c^1 x rm^2.6 is a stress (rm, tau_ratio are ratios), G^0.3 x kn^0.7 a stiffness
// (both scale the force at a given compression; a product G x kn^e with e != 0 is not one, and
// its width is G's at a fixed kn). The least variance e' C e under w' e = 1 is at
// e = C^-1 w / (w' C^-1 w), variance 1 / (w' C^-1 w) (Lagrange); with the lead alone that is the
// regression of the lead's ln on the others', e = P_0. / P_00 with P = C^-1. Its value
// prod theta_j^e_j x exp(sum e_j theta_j) (the second product over the linear ones: a spread of
// bond strengths lowers a rock's strength as exp(-b cov), the weakest bonds breaking first) is
// summarised by the quantiles of the samples' values, so the other parameters' uncertainty is
// in it.
struct CombinationRequest {
  std::string label;                // "strength", "stiffness"
  std::vector<std::string> names;   // factor names, the lead first; names not among the factors are left out
  std::vector<std::string> unit_members;  // of names, those whose exponents sum to 1 (empty: the lead alone)
};

struct SummaryOptions {
  double unidentified_fraction = 0.8;  // flag at a 95 % interval this fraction of the prior's or wider
  int prior_samples = 20000;           // uniform draws of the box for the prior's interval of a direction
  std::uint64_t seed = 1;              // of those draws
  std::vector<CombinationRequest> combinations;  // groups whose best-known product is reported
};

struct ParameterSummary {
  std::string name;                // the factor's
  double median = 0.0, mean = 0.0; // natural units (the factor's)
  double lower95 = 0.0, upper95 = 0.0;  // 2.5 % and 97.5 % quantiles (natural units)
  double prior_fraction = 0.0;     // the interval's width in coded units over the prior's range (2)
  bool not_identified = false;     // prior_fraction >= unidentified_fraction
};

struct PrincipalDirection {
  Eigen::VectorXd exponents;       // e over log_parameters, unit norm, the largest |e_j| positive
  Eigen::VectorXd exponents_scaled;// e scaled so its largest |e_j| is 1 (the form "a x b^2.4")
  double sd_log = 0.0;             // posterior sd of sum_j e_j ln theta_j (sqrt of the eigenvalue)
  double relative_half_width95 = 0.0;  // exp((q97.5 - q2.5) / 2) - 1 of that sum: "known to +-x"
  double prior_fraction = 0.0;     // its 95 % width over the prior's 95 % width of the same sum
  bool not_identified = false;     // prior_fraction >= unidentified_fraction
  std::string text;                // e.g. "sigma_c^1 x rm^2.4 to +-5 %"
};

struct ParameterCombination {
  std::string label;
  std::vector<std::string> names;   // the parameters used, the lead first
  Eigen::VectorXd exponents;        // of each; the unit members' sum to 1
  std::vector<bool> linear;         // of each: enters as exp(e theta) (its range starts at 0) instead of theta^e
  double median = 0.0, lower95 = 0.0, upper95 = 0.0;  // of prod theta_j^e_j (natural units' product)
  double relative_half_width95 = 0.0;  // sqrt(upper95 / lower95) - 1: "known to +-x"
  std::string text;                 // "sigma_c^1 x radius_multiplier^2.6 = 3.1e8 (2.8e8 .. 3.4e8), +-9.2 %"
  bool ok = false;                  // false when the lead is not a free log-eligible parameter
};

struct PosteriorSummary {
  std::vector<ParameterSummary> parameters;
  Eigen::MatrixXd correlation;          // of the coded values (= of ln theta for log-scaled factors)
  std::vector<int> log_parameters;      // factors with low > 0, whose logarithms the directions use
  std::vector<PrincipalDirection> directions;  // best known first (ascending sd_log)
  std::vector<ParameterCombination> combinations;  // one per SummaryOptions::combinations entry
};

// coded: samples x d in [-1, 1] (posterior_sampler.hpp's PosteriorSamples::u); factors: the d
// factors in the same order (doe::to_natural maps them). Throws std::invalid_argument when the
// sizes disagree or there are fewer than 2 samples.
PosteriorSummary summarise_posterior(const Eigen::MatrixXd& coded, const std::vector<doe::Factor>& factors,
                                     const SummaryOptions& o = {});

// The group's best-known combination over the samples (coded, as summarise_posterior takes them).
ParameterCombination best_combination(const Eigen::MatrixXd& coded, const std::vector<doe::Factor>& factors,
                                      const CombinationRequest& request);

struct TargetInformation {
  Eigen::MatrixXd sensitivity;         // targets x d: |d mu_k / du_j| / sqrt(v_k) (per coded unit)
  Eigen::MatrixXd variance_reduction;  // targets x d: fraction of var(u_j) target k removes, given the others
};

TargetInformation target_information(const std::vector<TargetModel>& targets, const Eigen::VectorXd& mode);

}  // namespace bpmcal::calib
