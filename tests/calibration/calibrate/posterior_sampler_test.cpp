// The ensemble sampler on posteriors whose moments are known in closed form, its diagnostics on
// sequences of known correlation, and the calibration likelihood term by term.
#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <limits>

#include "calibration/calibrate/posterior_sampler.hpp"
#include "rng/rng.hpp"

using namespace bpmcal::calib;
using bpmcal::Rng;

namespace {

// A correlated 2-D Gaussian well inside the box (5 sd from every edge).
struct Gauss2 {
  Eigen::Vector2d m{0.2, -0.1};
  Eigen::Matrix2d S = (Eigen::Matrix2d() << 0.15 * 0.15, 0.8 * 0.15 * 0.1, 0.8 * 0.15 * 0.1, 0.1 * 0.1).finished();
  LogDensity density() const {
    const Eigen::Matrix2d P = S.inverse();
    const Eigen::Vector2d mm = m;
    return [P, mm](const Eigen::VectorXd& u) { return -0.5 * (u - mm).dot(P * (u - mm)); };
  }
};

double quantile(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  const double h = p * static_cast<double>(v.size() - 1);
  const std::size_t i = static_cast<std::size_t>(h);
  return v[i] + (h - static_cast<double>(i)) * (v[std::min(i + 1, v.size() - 1)] - v[i]);
}

}  // namespace

TEST_CASE("posterior sampler: a correlated Gaussian's mean, covariance and 95 % intervals come back within Monte-Carlo error") {
  const Gauss2 g;
  SamplerOptions o;
  o.seed = 7;
  const PosteriorSamples s = sample_posterior(g.density(), 2, o);
  REQUIRE(s.ok);
  const Eigen::Index n = s.u.rows();
  CHECK(n == 3 * 24 * 300);
  const Eigen::RowVector2d mean = s.u.colwise().mean();
  const Eigen::MatrixXd c = s.u.rowwise() - mean;
  const Eigen::Matrix2d cov = c.transpose() * c / static_cast<double>(n - 1);
  for (int j = 0; j < 2; ++j) {
    const double sd = std::sqrt(g.S(j, j));
    INFO("parameter " << j << " ess " << s.ess(j) << " r-hat " << s.r_hat(j));
    CHECK(s.ess(j) > 1000.0);
    CHECK(s.r_hat(j) < 1.05);
    // Monte-Carlo standard errors: sd / sqrt(ESS) for the mean, var sqrt(2 / ESS) for the variance.
    CHECK(std::abs(mean(j) - g.m(j)) < 4.0 * sd / std::sqrt(s.ess(j)));
    CHECK(std::abs(cov(j, j) - g.S(j, j)) < 4.0 * g.S(j, j) * std::sqrt(2.0 / s.ess(j)));
    std::vector<double> v(static_cast<std::size_t>(n));
    for (Eigen::Index i = 0; i < n; ++i) v[static_cast<std::size_t>(i)] = s.u(i, j);
    // The 95 % interval's ends against m -/+ 1.96 sd (the quantiles' MC error is ~0.05 sd here).
    CHECK(quantile(v, 0.025) == Approx(g.m(j) - 1.96 * sd).margin(0.15 * sd));
    CHECK(quantile(v, 0.975) == Approx(g.m(j) + 1.96 * sd).margin(0.15 * sd));
  }
  CHECK(cov(0, 1) / std::sqrt(cov(0, 0) * cov(1, 1)) == Approx(0.8).margin(0.03));
  // Goodman & Weare's stretch move on a Gaussian accepts around half its proposals.
  CHECK(s.acceptance_rate > 0.3);
  CHECK(s.acceptance_rate < 0.8);
  // The mode by BOBYQA is the Gaussian's mean.
  CHECK((s.mode - g.m).norm() < 1e-4);
}

TEST_CASE("posterior sampler: the same seed gives identical samples, another seed others") {
  const Gauss2 g;
  SamplerOptions o;
  o.steps = 200;
  o.burn_in = 50;
  o.seed = 3;
  const PosteriorSamples a = sample_posterior(g.density(), 2, o);
  const PosteriorSamples b = sample_posterior(g.density(), 2, o);
  CHECK(a.u == b.u);
  CHECK(a.log_density == b.log_density);
  o.seed = 4;
  const PosteriorSamples c = sample_posterior(g.density(), 2, o);
  CHECK((a.u - c.u).cwiseAbs().maxCoeff() > 0.01);
}

TEST_CASE("posterior sampler: a density that is flat on the box is sampled uniformly, ends included") {
  SamplerOptions o;
  o.seed = 11;
  const PosteriorSamples s = sample_posterior([](const Eigen::VectorXd&) { return 0.0; }, 3, o);
  REQUIRE(s.ok);
  for (int j = 0; j < 3; ++j) {
    // Uniform on [-1, 1]: mean 0, variance 1/3; MC error with ESS > 1000 is < 0.04 for the mean.
    CHECK(std::abs(s.u.col(j).mean()) < 0.06);
    const double var = (s.u.col(j).array() - s.u.col(j).mean()).square().mean();
    CHECK(var == Approx(1.0 / 3.0).margin(0.03));
    CHECK(s.u.col(j).maxCoeff() <= 1.0);
    CHECK(s.u.col(j).minCoeff() >= -1.0);
  }
}

TEST_CASE("posterior sampler: split R-hat and ESS against sequences of known behaviour") {
  Rng rng(5);
  // Independent draws: R-hat ~ 1, ESS ~ the number of draws.
  Eigen::MatrixXd iid(1000, 4);
  for (Eigen::Index i = 0; i < iid.size(); ++i) iid.data()[i] = rng.normal_box_muller();
  CHECK(split_r_hat(iid) == Approx(1.0).margin(0.01));
  CHECK(effective_sample_size(iid) == Approx(4000.0).epsilon(0.15));
  // AR(1) with phi = 0.9: integrated autocorrelation time (1 + phi) / (1 - phi) = 19.
  Eigen::MatrixXd ar(20000, 2);
  for (int c = 0; c < 2; ++c) {
    double x = rng.normal_box_muller() / std::sqrt(1.0 - 0.81);
    for (int i = 0; i < 20000; ++i) ar(i, c) = x = 0.9 * x + rng.normal_box_muller();
  }
  CHECK(effective_sample_size(ar) == Approx(40000.0 / 19.0).epsilon(0.2));
  // Two sequences about different means: R-hat far above 1.
  Eigen::MatrixXd apart = iid.leftCols(2);
  apart.col(1).array() += 3.0;
  CHECK(split_r_hat(apart) > 1.5);
}

TEST_CASE("posterior sampler: the calibration likelihood adds the measured, emulator and batch variances") {
  GpData data;
  data.u = (Eigen::MatrixXd(5, 1) << -1.0, -0.5, 0.0, 0.5, 1.0).finished();
  data.y = 2.0 * data.u.col(0);
  data.noise_variance = Eigen::VectorXd::Constant(5, 0.01);
  GpHyperparameters h;
  h.log_length = Eigen::VectorXd::Constant(1, 0.0);
  h.log_signal_variance = std::log(0.1);
  const GpEmulator e = make_gp_emulator(data, GpOptions{}, h);
  REQUIRE(e.ok());
  TargetModel t{&e, 0.7, 0.1, [](const Eigen::VectorXd& u) { return 0.02 * (1.0 + u(0) * u(0)); }};
  const Eigen::VectorXd u = Eigen::VectorXd::Constant(1, 0.3);
  const GpPrediction p = e.predict(u);
  const double v = 0.01 + p.latent_variance + 0.02 * 1.09;
  const double expected = -0.5 * (0.7 - p.mean) * (0.7 - p.mean) / v - 0.5 * std::log(2.0 * M_PI * v);
  CHECK(calibration_log_likelihood({t}, u) == Approx(expected).epsilon(1e-12));
  CHECK(calibration_log_likelihood({t}, Eigen::VectorXd::Constant(1, 1.01)) == -std::numeric_limits<double>::infinity());
  // A prior adds; two targets add.
  const LogDensity post = calibration_log_posterior({t, t}, [](const Eigen::VectorXd& x) { return -x(0); });
  CHECK(post(u) == Approx(2.0 * expected - 0.3).epsilon(1e-12));
  // The lab's floor: the emulator taken as exact and no batch term leave the measured variance alone.
  TargetModel exact = t;
  exact.emulator_variance = false;
  exact.batch_variance = {};
  const double floor = -0.5 * (0.7 - p.mean) * (0.7 - p.mean) / 0.01 - 0.5 * std::log(2.0 * M_PI * 0.01);
  CHECK(calibration_log_likelihood({exact}, u) == Approx(floor).epsilon(1e-12));
  REQUIRE(p.latent_variance > 1e-4);  // so that the two differ by more than rounding
  CHECK(calibration_log_likelihood({exact}, u) != Approx(expected).epsilon(1e-6));
}

TEST_CASE("posterior sampler: too few walkers for the dimension are refused by name") {
  SamplerOptions o;
  o.walkers = 6;
  CHECK_THROWS_WITH(sample_posterior([](const Eigen::VectorXd&) { return 0.0; }, 3, o), Catch::Contains("SamplerOptions.walkers"));
}

TEST_CASE("posterior sampler: a density that is zero everywhere returns a status, not samples") {
  SamplerOptions o;
  o.steps = 40;
  const PosteriorSamples s = sample_posterior([](const Eigen::VectorXd&) { return -std::numeric_limits<double>::infinity(); }, 2, o);
  CHECK_FALSE(s.ok);
  CHECK_THAT(s.message, Catch::Contains("finite density"));
}

namespace {

// The posterior stage's final options (posterior_stage.cpp, sampler_options) for d parameters.
SamplerOptions stage_options(int d, std::uint64_t seed) {
  SamplerOptions o;
  o.walkers = std::max(32, 2 * d + 4);
  o.chains = 4;
  o.burn_in = 1500;
  o.steps = 3000;
  o.thin = 10;
  o.seed = seed;
  return o;
}

}  // namespace

TEST_CASE("posterior sampler: a twisted Gaussian (banana) comes back with its closed-form moments and R-hat below 1.1") {
  // u1 = z1, u2 = z2 + b (z1^2 - a^2), z1 ~ N(0, a^2), z2 ~ N(0, c^2) (Haario et al. 1999's
  // twisted Gaussian): E u2 = 0, var u1 = a^2, var u2 = c^2 + 2 b^2 a^4, cov(u1, u2) = 0,
  // E[u1^2 u2] = 2 b a^4. The box cuts z1 at 4 a (6e-5 of the mass): a negligible truncation.
  // The ridge is 0.05 thick about a parabola whose arms reach 0.5 (at c = 0.02 both moves need
  // four times the steps for the variance of u2 to come within 10 %).
  const double a = 0.25, b = 1.0, c = 0.05;
  const LogDensity f = [=](const Eigen::VectorXd& u) {
    const double z2 = u(1) - b * (u(0) * u(0) - a * a);
    return -0.5 * u(0) * u(0) / (a * a) - 0.5 * z2 * z2 / (c * c);
  };
  const PosteriorSamples s = sample_posterior(f, 2, stage_options(2, 21));
  REQUIRE(s.ok);
  const Eigen::VectorXd u1 = s.u.col(0), u2 = s.u.col(1);
  const double n = static_cast<double>(s.u.rows());
  const double var1 = (u1.array() - u1.mean()).square().sum() / n, var2 = (u2.array() - u2.mean()).square().sum() / n;
  const double var2_true = c * c + 2.0 * b * b * std::pow(a, 4);
  INFO("r-hat " << s.r_hat.transpose() << " ess " << s.ess.transpose());
  CHECK(s.r_hat.maxCoeff() < 1.1);
  CHECK(s.ess.minCoeff() > 500.0);
  CHECK(std::abs(u1.mean()) < 4.0 * a / std::sqrt(s.ess(0)));
  CHECK(std::abs(u2.mean()) < 4.0 * std::sqrt(var2_true / s.ess(1)));
  CHECK(var1 == Approx(a * a).epsilon(4.0 * std::sqrt(2.0 / s.ess(0))));
  CHECK(var2 == Approx(var2_true).epsilon(4.0 * std::sqrt(2.0 / s.ess(1))));
  CHECK(((u1.array() - u1.mean()) * (u2.array() - u2.mean())).mean() == Approx(0.0).margin(0.1 * a * std::sqrt(var2_true)));
  CHECK((u1.array().square() * u2.array()).mean() == Approx(2.0 * b * std::pow(a, 4)).epsilon(0.2));
}

TEST_CASE("posterior sampler: a 7-parameter Gaussian ridge (sds 0.01 to 0.25, rotated) mixes: R-hat below 1.1, its variances back") {
  // The shape of the calibration's posteriors: one direction fixed to 1 %, one to 3 %, the rest
  // loose, none along an axis. Covariance R diag(sd^2) R' with R a fixed random rotation.
  const int d = 7;
  Rng rng(13);
  Eigen::MatrixXd g(d, d);
  for (Eigen::Index i = 0; i < g.size(); ++i) g.data()[i] = rng.normal_box_muller();
  const Eigen::MatrixXd R = Eigen::HouseholderQR<Eigen::MatrixXd>(g).householderQ();
  Eigen::VectorXd sd(d);
  sd << 0.01, 0.03, 0.1, 0.2, 0.22, 0.24, 0.25;
  const Eigen::MatrixXd S = R * sd.array().square().matrix().asDiagonal() * R.transpose();
  const Eigen::MatrixXd P = S.inverse();
  const PosteriorSamples s = sample_posterior([P](const Eigen::VectorXd& u) { return -0.5 * u.dot(P * u); }, d, stage_options(d, 5));
  REQUIRE(s.ok);
  INFO("r-hat " << s.r_hat.transpose() << " ess " << s.ess.transpose());
  CHECK(s.r_hat.maxCoeff() < 1.1);
  CHECK(s.ess.minCoeff() > 300.0);
  const Eigen::MatrixXd c = s.u.rowwise() - s.u.colwise().mean();
  const Eigen::MatrixXd C = c.transpose() * c / static_cast<double>(s.u.rows() - 1);
  for (int j = 0; j < d; ++j) CHECK(C(j, j) == Approx(S(j, j)).epsilon(4.0 * std::sqrt(2.0 / s.ess(j))));
  // The sd along each principal direction: the best-fixed one to within 10 %.
  for (int k = 0; k < d; ++k) {
    const double v = R.col(k).dot(C * R.col(k));
    CHECK(std::sqrt(v) == Approx(sd(k)).epsilon(0.1));
  }
}

TEST_CASE("posterior sampler: differential-evolution moves off give the stretch move alone, and are refused outside [0, 1]") {
  const Gauss2 g;
  SamplerOptions o;
  o.steps = 200;
  o.burn_in = 50;
  o.de_fraction = 0.0;
  const PosteriorSamples a = sample_posterior(g.density(), 2, o);
  o.de_fraction = 1.0;
  const PosteriorSamples b = sample_posterior(g.density(), 2, o);
  CHECK((a.u - b.u).cwiseAbs().maxCoeff() > 0.01);
  o.de_fraction = 1.5;
  CHECK_THROWS_WITH(sample_posterior(g.density(), 2, o), Catch::Contains("SamplerOptions.de_fraction"));
}

