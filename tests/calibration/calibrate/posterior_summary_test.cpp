// The posterior summary on samples whose structure is built in: a ridge ln a + 2 ln b = const
// must come back as the exponents (1, 2)/sqrt 5 with its known width, the direction along the
// ridge and the parameter a as not identified; the target table against diagonal closed forms.
#include <catch2/catch.hpp>
#include <cmath>

#include "calibration/calibrate/posterior_summary.hpp"
#include "rng/rng.hpp"

using namespace bpmcal::calib;
using bpmcal::Rng;

TEST_CASE("posterior summary: a ridge ln a + 2 ln b = const reports exponents (1, 2)/sqrt 5, its width, and the open direction") {
  // a in [1, 100] and b in [0.1, 10], both log-coded: ln a = ln 10 (1 + u1), ln b = ln 10 u2.
  const std::vector<bpmcal::doe::Factor> f = {{"a", 1.0, 100.0, "Pa", bpmcal::doe::Scale::log, 2},
                                              {"b", 0.1, 10.0, "", bpmcal::doe::Scale::log, 2}};
  // u1 + 2 u2 = eps, eps ~ N(0, 0.01^2): ln a + 2 ln b = ln 10 (1 + eps), along the ridge u2 uniform on [-0.45, 0.45].
  Rng rng(3);
  const int n = 20000;
  Eigen::MatrixXd u(n, 2);
  for (int i = 0; i < n; ++i) {
    u(i, 1) = rng.uniform(-0.45, 0.45);
    u(i, 0) = -2.0 * u(i, 1) + 0.01 * rng.normal_box_muller();
  }
  const PosteriorSummary s = summarise_posterior(u, f);
  REQUIRE(s.directions.size() == 2);
  REQUIRE(s.log_parameters == std::vector<int>{0, 1});
  const PrincipalDirection& best = s.directions[0];
  CHECK(best.exponents(0) == Approx(1.0 / std::sqrt(5.0)).margin(1e-3));
  CHECK(best.exponents(1) == Approx(2.0 / std::sqrt(5.0)).margin(1e-3));
  CHECK(best.exponents_scaled(0) == Approx(0.5).margin(2e-3));
  CHECK(best.exponents_scaled(1) == Approx(1.0));
  // sd of (ln a + 2 ln b)/sqrt 5 = ln 10 x 0.01 / sqrt 5; the 95 % half-width 1.96 of those.
  const double sd = std::log(10.0) * 0.01 / std::sqrt(5.0);
  CHECK(best.sd_log == Approx(sd).epsilon(0.03));
  CHECK(best.relative_half_width95 == Approx(std::expm1(1.96 * sd)).epsilon(0.05));
  CHECK_FALSE(best.not_identified);
  CHECK_THAT(best.text, Catch::StartsWith("a^0.5 x b^1 to +-"));
  // Along the ridge, (2 ln a - ln b)/sqrt 5 = ln 10 (2 - 5 u2 + 2 eps)/sqrt 5: 95 % width
  // 0.95 x 4.5 ln 10/sqrt 5, against the prior's 4.74 ln 10/sqrt 5 (the trapezoid of 2 u1 - u2): 0.90.
  const PrincipalDirection& open = s.directions[1];
  CHECK(std::abs(open.exponents(0)) == Approx(2.0 / std::sqrt(5.0)).margin(1e-3));
  CHECK(open.exponents(0) * open.exponents(1) < 0.0);
  CHECK(open.prior_fraction == Approx(0.95 * 4.5 / 4.735).epsilon(0.03));
  CHECK(open.not_identified);
  // a alone: u1 spans [-0.9, 0.9], a 95 % interval of 0.855 of the prior's range; b only 0.43.
  CHECK(s.parameters[0].not_identified);
  CHECK(s.parameters[0].prior_fraction == Approx(0.855).epsilon(0.02));
  CHECK_FALSE(s.parameters[1].not_identified);
  CHECK(s.parameters[1].median == Approx(1.0).epsilon(0.03));
  CHECK(s.parameters[1].lower95 == Approx(std::pow(10.0, -0.4275)).epsilon(0.03));
  CHECK(s.correlation(0, 1) == Approx(-1.0).margin(1e-3));
  CHECK(s.correlation(0, 0) == Approx(1.0));
}

TEST_CASE("posterior summary: each target's sensitivity and share of a parameter's variance, against diagonal closed forms") {
  // Two noise-free linear targets: mu_1 = u1 (measured to 0.1), mu_2 = 3 u2 (to 0.2).
  GpData d1, d2;
  Rng rng(9);
  d1.u.resize(8, 2);
  for (Eigen::Index i = 0; i < d1.u.size(); ++i) d1.u.data()[i] = rng.uniform(-1.0, 1.0);
  d2.u = d1.u;
  d1.y = d1.u.col(0);
  d2.y = 3.0 * d1.u.col(1);
  d1.noise_variance = d2.noise_variance = Eigen::VectorXd::Zero(8);
  GpHyperparameters h;
  h.log_length = Eigen::VectorXd::Constant(2, std::log(1.0));
  h.log_signal_variance = std::log(1e-6);  // the linear mean carries all of it
  const GpEmulator e1 = make_gp_emulator(d1, GpOptions{}, h), e2 = make_gp_emulator(d2, GpOptions{}, h);
  REQUIRE(e1.ok());
  REQUIRE(e2.ok());
  const std::vector<TargetModel> t = {{&e1, 0.0, 0.1, {}}, {&e2, 0.0, 0.2, {}}};
  const TargetInformation info = target_information(t, Eigen::Vector2d(0.1, -0.2));
  CHECK(info.sensitivity(0, 0) == Approx(1.0 / 0.1).epsilon(1e-4));
  CHECK(info.sensitivity(0, 1) == Approx(0.0).margin(1e-3));
  CHECK(info.sensitivity(1, 1) == Approx(3.0 / 0.2).epsilon(1e-4));
  // F = diag(3 + 100, 3 + 225): target 1 takes u1's variance from 1/3 to 1/103.
  CHECK(info.variance_reduction(0, 0) == Approx(1.0 - 3.0 / 103.0).epsilon(1e-4));
  CHECK(info.variance_reduction(1, 1) == Approx(1.0 - 3.0 / 228.0).epsilon(1e-4));
  CHECK(info.variance_reduction(0, 1) == Approx(0.0).margin(1e-4));
  CHECK(info.variance_reduction(1, 0) == Approx(0.0).margin(1e-4));
}

TEST_CASE("posterior summary: mismatched factors are refused") {
  const std::vector<bpmcal::doe::Factor> f = {{"a", 1.0, 2.0, "", bpmcal::doe::Scale::linear, 2}};
  CHECK_THROWS_WITH(summarise_posterior(Eigen::MatrixXd::Zero(10, 2), f), Catch::Contains("2 sample columns for 1 factors"));
}

TEST_CASE("posterior summary: a group's best-known product comes back with the lead's exponent 1, its value and its width") {
  // The ridge of the first case, ln a + 2 ln b = ln 10 (1 + eps), and c (log-coded) and spread
  // (linear, from 0) uniform apart from it: the group is best known as a^1 b^2 c^0 exp(0 spread)
  // = 10 exp(ln 10 eps), 95 %: 10^(1 +- 1.96 x 0.01).
  const std::vector<bpmcal::doe::Factor> f = {{"a", 1.0, 100.0, "Pa", bpmcal::doe::Scale::log, 2},
                                              {"b", 0.1, 10.0, "", bpmcal::doe::Scale::log, 2},
                                              {"c", 0.5, 2.0, "", bpmcal::doe::Scale::log, 2},
                                              {"spread", 0.0, 0.5, "", bpmcal::doe::Scale::linear, 2}};
  Rng rng(4);
  const int n = 20000;
  Eigen::MatrixXd u(n, 4);
  for (int i = 0; i < n; ++i) {
    u(i, 1) = rng.uniform(-0.45, 0.45);
    u(i, 0) = -2.0 * u(i, 1) + 0.01 * rng.normal_box_muller();
    u(i, 2) = rng.uniform(-1.0, 1.0);
    u(i, 3) = rng.uniform(-1.0, 1.0);
  }
  const ParameterCombination k = best_combination(u, f, {"strength", {"a", "b", "c", "spread"}, {}});
  REQUIRE(k.ok);
  REQUIRE(k.names == std::vector<std::string>{"a", "b", "c", "spread"});
  CHECK(k.linear == std::vector<bool>{false, false, false, true});  // spread's range starts at 0: exp(e spread)
  CHECK(k.exponents(0) == 1.0);
  CHECK(k.exponents(1) == Approx(2.0).margin(0.01));
  CHECK(k.exponents(2) == Approx(0.0).margin(0.01));
  CHECK(k.exponents(3) == Approx(0.0).margin(0.02));
  CHECK(k.median == Approx(10.0).epsilon(0.003));
  CHECK(k.lower95 == Approx(std::pow(10.0, 1.0 - 1.96 * 0.01)).epsilon(0.005));
  CHECK(k.upper95 == Approx(std::pow(10.0, 1.0 + 1.96 * 0.01)).epsilon(0.005));
  CHECK(k.relative_half_width95 == Approx(std::pow(10.0, 1.96 * 0.01) - 1.0).epsilon(0.05));
  CHECK_THAT(k.text, Catch::StartsWith("a^1 x b^2"));
  // Through summarise_posterior, and a group whose lead is not a parameter here.
  SummaryOptions o;
  o.combinations = {{"strength", {"a", "b"}, {}}, {"stiffness", {"kn", "a"}, {}}};
  const PosteriorSummary s = summarise_posterior(u, f, o);
  REQUIRE(s.combinations.size() == 2);
  CHECK(s.combinations[0].ok);
  CHECK(s.combinations[0].median == Approx(10.0).epsilon(0.003));
  CHECK_FALSE(s.combinations[1].ok);
  // A spread that trades with a: ln a = 2.3 + 4 spread + noise, so a exp(-4 spread) is fixed.
  Eigen::MatrixXd w(n, 2);
  for (int i = 0; i < n; ++i) {
    w(i, 1) = rng.uniform(-1.0, 1.0);  // spread = 0.25 (1 + w1)
    const double ln_a = std::log(10.0) + 4.0 * 0.25 * (1.0 + w(i, 1)) + 0.01 * rng.normal_box_muller();
    w(i, 0) = ln_a / std::log(10.0) - 1.0;
  }
  const ParameterCombination t = best_combination(w, {f[0], f[3]}, {"strength", {"a", "spread"}, {}});
  REQUIRE(t.ok);
  CHECK(t.exponents(1) == Approx(-4.0).epsilon(0.01));
  CHECK(t.median == Approx(10.0).epsilon(0.003));
  CHECK_THAT(t.text, Catch::StartsWith("a^1 x exp(-4"));
}

TEST_CASE("posterior summary: a group's best-known product is the lead's regression on the others, 1 / P_00 its variance") {
  // A Gaussian posterior of (ln a, ln b, ln c) with covariance S = L L' for a fixed L: the least
  // variance of ln a + e_b ln b + e_c ln c is 1 / P_00 (P = S^-1) at e = P_0. / P_00. The
  // least eigenvector of S scaled to a's exponent 1 is another such product: here, where b is
  // known best and a has a small share in that direction, one far wider.
  Eigen::Matrix3d L;
  L << 0.5, 0.0, 0.0,
       0.004, 0.01, 0.0,
       0.3, 0.05, 0.2;
  const Eigen::Matrix3d S = L * L.transpose();
  const Eigen::Matrix3d P = S.inverse();
  const std::vector<bpmcal::doe::Factor> f = {{"a", 1.0, std::exp(2.0), "Pa", bpmcal::doe::Scale::log, 2},
                                              {"b", 1.0, std::exp(2.0), "", bpmcal::doe::Scale::log, 2},
                                              {"c", 1.0, std::exp(2.0), "", bpmcal::doe::Scale::log, 2}};
  Rng rng(11);
  const int n = 200000;  // b's exponent then has a sampling error of about 0.02
  Eigen::MatrixXd u(n, 3);  // coded: ln theta = 1 + u for these ranges
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d z(rng.normal_box_muller(), rng.normal_box_muller(), rng.normal_box_muller());
    u.row(i) = (L * z).transpose();
  }
  const ParameterCombination k = best_combination(u, f, {"strength", {"a", "b", "c"}, {}});
  REQUIRE(k.ok);
  CHECK(k.exponents(0) == 1.0);
  CHECK(k.exponents(1) == Approx(P(0, 1) / P(0, 0)).margin(0.06));
  CHECK(k.exponents(2) == Approx(P(0, 2) / P(0, 0)).epsilon(0.02));
  const double sd = std::sqrt(1.0 / P(0, 0));
  CHECK(k.relative_half_width95 == Approx(std::expm1(1.96 * sd)).epsilon(0.03));
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(S);
  const Eigen::Vector3d e = es.eigenvectors().col(0) / es.eigenvectors()(0, 0);
  const double sd_eigen = std::sqrt(e.dot(S * e));
  CHECK(sd_eigen > 1.5 * sd);
}

TEST_CASE("posterior summary: a group whose members all carry its unit gets the product with exponents summing to 1") {
  // Two stiffnesses whose level 0.25 ln a + 0.75 ln b is fixed to sd 0.01 (as a rock's curve
  // fixes its stiffness level), the other direction open: with both as unit members the best
  // product is a^0.25 x b^0.75 (exponents summing to 1: it scales as a stiffness), known to
  // +-1.96 %; with the lead alone it is a^1 x b^3, the same ridge four times as wide in ln.
  const std::vector<bpmcal::doe::Factor> f = {{"a", 1.0, std::exp(2.0), "Pa", bpmcal::doe::Scale::log, 2},
                                              {"b", 1.0, std::exp(2.0), "N/m3", bpmcal::doe::Scale::log, 2}};
  Rng rng(21);
  const int n = 40000;
  Eigen::MatrixXd u(n, 2);  // ln theta = 1 + u
  for (int i = 0; i < n; ++i) {
    u(i, 1) = rng.uniform(-0.3, 0.3);
    u(i, 0) = 4.0 * 0.01 * rng.normal_box_muller() - 3.0 * u(i, 1);
  }
  const ParameterCombination k = best_combination(u, f, {"stiffness", {"a", "b"}, {"a", "b"}});
  REQUIRE(k.ok);
  CHECK(k.exponents(0) == Approx(0.25).margin(0.003));
  CHECK(k.exponents(1) == Approx(0.75).margin(0.003));
  CHECK(k.exponents.sum() == Approx(1.0));
  CHECK(k.median == Approx(std::exp(1.0)).epsilon(0.002));
  CHECK(k.relative_half_width95 == Approx(std::expm1(1.96 * 0.01)).epsilon(0.05));
  CHECK_THAT(k.text, Catch::StartsWith("a^0.2") && Catch::Contains(" x b^0.7"));
  const ParameterCombination lead = best_combination(u, f, {"stiffness", {"a", "b"}, {}});
  CHECK(lead.exponents(0) == 1.0);
  CHECK(lead.exponents(1) == Approx(3.0).margin(0.01));
  CHECK(lead.relative_half_width95 == Approx(std::expm1(4.0 * 1.96 * 0.01)).epsilon(0.05));
  // A unit member that is not the lead alone is refused (the lead must carry the group's unit).
  CHECK_FALSE(best_combination(u, f, {"stiffness", {"a", "b"}, {"b"}}).ok);
}
