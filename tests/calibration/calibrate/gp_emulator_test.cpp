// The Gaussian-process emulator against closed-form truths: known functions, brute-force
// leave-one-out refits, finite differences, and the influence a point's own noise gives it.
#include <catch2/catch.hpp>
#include <cmath>

#include "calibration/calibrate/gp_emulator.hpp"
#include "rng/rng.hpp"

using namespace bpmcal::calib;
using bpmcal::Rng;

namespace {

Eigen::MatrixXd uniform_points(int n, int d, std::uint64_t seed) {
  Rng rng(seed);
  Eigen::MatrixXd u(n, d);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < d; ++j) u(i, j) = rng.uniform(-1.0, 1.0);
  return u;
}

double smooth(const Eigen::VectorXd& u) { return std::sin(2.0 * u(0)) * std::cos(u(1)) + 0.5 * u(0) * u(0); }
double quadratic(const Eigen::VectorXd& u) { return 1.0 + 0.8 * u(0) - 0.5 * u(1) + 0.6 * u(0) * u(1) - 0.7 * u(1) * u(1); }

}  // namespace

TEST_CASE("gp emulator: noise-free points are interpolated to 1e-6 and the function between them to 2 %") {
  for (GpKernel kern : {GpKernel::matern52, GpKernel::squared_exponential}) {
    GpData data;
    data.u = uniform_points(40, 2, 11);
    data.y.resize(40);
    for (int i = 0; i < 40; ++i) data.y(i) = smooth(data.u.row(i).transpose());
    data.noise_variance = Eigen::VectorXd::Zero(40);
    GpOptions o;
    o.kernel = kern;
    const GpEmulator g = fit_gp_emulator(data, o);
    REQUIRE(g.ok());
    for (int i = 0; i < 40; ++i) {
      const GpPrediction p = g.predict(data.u.row(i).transpose());
      CHECK(std::abs(p.mean - data.y(i)) < 1e-6);
      CHECK(p.latent_variance < 1e-6);
    }
    // Between the points: the function's range is ~2; 40 points in the square resolve it to
    // a few hundredths (a loose tolerance: the interpolation error, not the implementation's).
    const Eigen::MatrixXd t = uniform_points(100, 2, 12);
    double worst = 0.0;
    for (int i = 0; i < 100; ++i) {
      const Eigen::VectorXd u = t.row(i).transpose();
      worst = std::max(worst, std::abs(g.predict(u).mean - smooth(u)));
    }
    CHECK(worst < 0.04);
  }
}

TEST_CASE("gp emulator: with known per-point noise on 30 points the 95 % band holds the function at >= 90 % of test points") {
  Rng rng(21);
  GpData data;
  data.u = uniform_points(30, 2, 22);
  data.y.resize(30);
  data.noise_variance.resize(30);
  for (int i = 0; i < 30; ++i) {
    const double sd = 0.03 + 0.07 * (i % 3) / 2.0;  // 0.03, 0.065, 0.1: heteroscedastic
    data.noise_variance(i) = sd * sd;
    data.y(i) = quadratic(data.u.row(i).transpose()) + sd * rng.normal_box_muller();
  }
  const GpEmulator g = fit_gp_emulator(data, GpOptions{});
  REQUIRE(g.ok());
  const Eigen::MatrixXd t = uniform_points(400, 2, 23);
  int inside = 0;
  for (int i = 0; i < 400; ++i) {
    const Eigen::VectorXd u = t.row(i).transpose();
    const GpPrediction p = g.predict(u);
    if (std::abs(p.mean - quadratic(u)) <= 1.96 * std::sqrt(p.latent_variance)) ++inside;
  }
  INFO("inside " << inside << " of 400; " << g.message());
  CHECK(inside >= 360);
  // The observation variance adds the noise given for the new point.
  const GpPrediction p = g.predict(t.row(0).transpose(), 0.01);
  CHECK(p.observation_variance == Approx(p.latent_variance + 0.01));
}

TEST_CASE("gp emulator: closed-form leave-one-out residuals and variances equal brute-force refits") {
  Rng rng(31);
  GpData data;
  data.u = uniform_points(15, 3, 32);
  data.y.resize(15);
  data.noise_variance.resize(15);
  for (int i = 0; i < 15; ++i) {
    data.noise_variance(i) = 0.001 * (1 + i % 4);
    data.y(i) = data.u(i, 0) - 2.0 * data.u(i, 1) * data.u(i, 2) + std::sqrt(data.noise_variance(i)) * rng.normal_box_muller();
  }
  for (GpMean mean : {GpMean::constant, GpMean::linear}) {
    GpOptions o;
    o.mean = mean;
    o.fit_common_noise = true;
    const GpEmulator g = fit_gp_emulator(data, o);
    REQUIRE(g.ok());
    const GpLeaveOneOut loo = g.leave_one_out();
    double press = 0.0;
    for (int i = 0; i < 15; ++i) {
      GpData rest;
      rest.u.resize(14, 3);
      rest.y.resize(14);
      rest.noise_variance.resize(14);
      for (int k = 0, r = 0; k < 15; ++k)
        if (k != i) rest.u.row(r) = data.u.row(k), rest.y(r) = data.y(k), rest.noise_variance(r++) = data.noise_variance(k);
      const GpEmulator gi = make_gp_emulator(rest, o, g.hyperparameters());
      REQUIRE(gi.ok());
      const GpPrediction p = gi.predict(data.u.row(i).transpose(), data.noise_variance(i));
      CHECK(loo.residual(i) == Approx(data.y(i) - p.mean).epsilon(1e-6).margin(1e-9));
      CHECK(loo.variance(i) == Approx(p.observation_variance).epsilon(1e-6));
      press += (data.y(i) - p.mean) * (data.y(i) - p.mean);
    }
    CHECK(loo.press == Approx(press).epsilon(1e-6));
    const double ss = (data.y.array() - data.y.mean()).square().sum();
    CHECK(loo.predicted_r2 == Approx(1.0 - press / ss).epsilon(1e-6));
  }
}

TEST_CASE("gp emulator: a linear target with small noise on 14 points has predicted R^2 > 0.95") {
  Rng rng(41);
  GpData data;
  data.u = uniform_points(14, 3, 42);
  data.y.resize(14);
  data.noise_variance = Eigen::VectorXd::Constant(14, 0.02 * 0.02);
  for (int i = 0; i < 14; ++i) data.y(i) = 0.3 + 1.2 * data.u(i, 0) - 0.6 * data.u(i, 1) + 0.2 * data.u(i, 2) + 0.02 * rng.normal_box_muller();
  for (GpMean mean : {GpMean::constant, GpMean::linear}) {
    GpOptions o;
    o.mean = mean;
    const GpEmulator g = fit_gp_emulator(data, o);
    REQUIRE(g.ok());
    INFO("mean " << (mean == GpMean::linear ? "linear" : "constant") << ": " << g.message());
    CHECK(g.leave_one_out().predicted_r2 > 0.95);
  }
}

TEST_CASE("gp emulator: a point's larger noise lowers its pull, down to the prediction without it") {
  GpData data;
  data.u = uniform_points(12, 2, 51);
  data.y.resize(12);
  for (int i = 0; i < 12; ++i) data.y(i) = 0.5 * data.u(i, 0) + 0.25 * data.u(i, 1);
  data.y(5) += 1.0;  // an outlier
  data.noise_variance = Eigen::VectorXd::Constant(12, 1e-4);
  GpOptions o;
  o.mean = GpMean::linear;
  GpHyperparameters h;
  h.log_length = Eigen::VectorXd::Constant(2, std::log(0.7));
  h.log_signal_variance = std::log(0.25);
  const Eigen::VectorXd u5 = data.u.row(5).transpose();
  // The prediction at point 5 from the other eleven.
  GpData rest = data;
  rest.u.row(5) = data.u.row(11);
  rest.y(5) = data.y(11);
  rest.u.conservativeResize(11, Eigen::NoChange);
  rest.y.conservativeResize(11);
  rest.noise_variance.conservativeResize(11);
  const double without = make_gp_emulator(rest, o, h).predict(u5).mean;
  double last = std::numeric_limits<double>::infinity();
  for (double nv : {1e-4, 1e-2, 1.0, 1e2, 1e6}) {
    data.noise_variance(5) = nv;
    const double pull = std::abs(make_gp_emulator(data, o, h).predict(u5).mean - without);
    INFO("noise variance " << nv << ": pull " << pull);
    CHECK(pull < last);
    last = pull;
  }
  CHECK(last < 1e-5);  // at 1e6 the point carries ~1e-7 of its weight
  // With no extra noise the outlier is followed: most of its +1 shows.
  data.noise_variance(5) = 1e-4;
  CHECK(make_gp_emulator(data, o, h).predict(u5).mean - without > 0.9);
}

TEST_CASE("gp emulator: the mean's gradient equals central differences; the same data give bit-identical fits") {
  GpData data;
  data.u = uniform_points(20, 2, 61);
  data.y.resize(20);
  for (int i = 0; i < 20; ++i) data.y(i) = smooth(data.u.row(i).transpose());
  data.noise_variance = Eigen::VectorXd::Constant(20, 1e-4);
  for (GpKernel kern : {GpKernel::matern52, GpKernel::squared_exponential}) {
    GpOptions o;
    o.kernel = kern;
    const GpEmulator g = fit_gp_emulator(data, o);
    REQUIRE(g.ok());
    const Eigen::VectorXd u = (Eigen::VectorXd(2) << 0.13, -0.41).finished();
    const Eigen::VectorXd grad = g.mean_gradient(u);
    for (int j = 0; j < 2; ++j) {
      Eigen::VectorXd a = u, b = u;
      a(j) += 1e-5, b(j) -= 1e-5;
      CHECK(grad(j) == Approx((g.predict(a).mean - g.predict(b).mean) / 2e-5).epsilon(1e-5));
    }
    const GpEmulator g2 = fit_gp_emulator(data, o);
    CHECK(g2.hyperparameters().log_length == g.hyperparameters().log_length);
    CHECK(g2.hyperparameters().log_signal_variance == g.hyperparameters().log_signal_variance);
    CHECK(g2.predict(u).mean == g.predict(u).mean);
    CHECK(g2.predict(u).latent_variance == g.predict(u).latent_variance);
  }
}

TEST_CASE("gp emulator: mismatched sizes and negative noise are refused by name") {
  GpData data;
  data.u = uniform_points(5, 2, 71);
  data.y = Eigen::VectorXd::Zero(4);
  data.noise_variance = Eigen::VectorXd::Zero(5);
  CHECK_THROWS_WITH(fit_gp_emulator(data, GpOptions{}), Catch::Contains("GpData.y"));
  data.y = Eigen::VectorXd::Zero(5);
  data.noise_variance(2) = -1.0;
  CHECK_THROWS_WITH(fit_gp_emulator(data, GpOptions{}), Catch::Contains("GpData.noise_variance(2)"));
  // Three points cannot carry a linear mean in 2-D plus a process: a status, not a throw.
  data.noise_variance(2) = 0.0;
  GpData few = data;
  few.u.conservativeResize(3, Eigen::NoChange);
  few.y.conservativeResize(3);
  few.noise_variance.conservativeResize(3);
  const GpEmulator g = fit_gp_emulator(few, GpOptions{});
  CHECK_FALSE(g.ok());
  CHECK_THAT(g.message(), Catch::Contains("mean coefficients"));
}

TEST_CASE("gp emulator: the predicted R^2 over a subset reads only its points; a corner that breaks the trend lowers only the whole's") {
  // The smooth function plus a term that rises steeply only towards the corner (1, 1), as a
  // target can at a screening corner: on 40 points inside [-0.9, 0.9]^2 and the four corners.
  // Leaving the corner (1, 1) out asks for an extrapolation the others cannot make: its residual
  // dominates the PRESS of all 44 points, while the R^2 of the 40 inside stays high.
  GpData data;
  const Eigen::MatrixXd inside = uniform_points(40, 2, 7) * 0.9;
  data.u.resize(44, 2);
  data.u.topRows(40) = inside;
  data.u.bottomRows(4) << -1, -1, -1, 1, 1, -1, 1, 1;
  data.y.resize(44);
  for (int i = 0; i < 44; ++i)
    data.y(i) = smooth(data.u.row(i).transpose()) + 3.0 * std::exp(8.0 * (data.u(i, 0) + data.u(i, 1) - 2.0));
  data.noise_variance = Eigen::VectorXd::Constant(44, 1e-4);
  const GpEmulator g = fit_gp_emulator(data, GpOptions{});
  REQUIRE(g.ok());
  const GpLeaveOneOut l = g.leave_one_out();
  std::vector<bool> interior(44, true);
  for (int i = 40; i < 44; ++i) interior[static_cast<std::size_t>(i)] = false;
  const double r2_inside = predicted_r2_over(data.y, l, interior);
  // By hand over the 40: 1 - sum e^2 / sum (y - mean)^2.
  double mean = 0.0, ss = 0.0, press = 0.0;
  for (int i = 0; i < 40; ++i) mean += data.y(i) / 40.0;
  for (int i = 0; i < 40; ++i) {
    ss += (data.y(i) - mean) * (data.y(i) - mean);
    press += l.residual(i) * l.residual(i);
  }
  CHECK(r2_inside == Approx(1.0 - press / ss).epsilon(1e-12));
  INFO("all " << l.predicted_r2 << ", inside " << r2_inside);
  CHECK(r2_inside > 0.85);
  CHECK(l.predicted_r2 < 0.5);
  CHECK(predicted_r2_over(data.y, l, std::vector<bool>(44, true)) == Approx(l.predicted_r2).epsilon(1e-12));
  std::vector<bool> two(44, false);
  two[0] = two[1] = true;
  CHECK(std::isnan(predicted_r2_over(data.y, l, two)));
}

TEST_CASE("gp emulator: the fitted noise scale finds the independent part of the given noise, as common random numbers leave it") {
  // Each point is given the noise variance s^2 = 0.01 its "batch" shows, but three quarters of
  // it is an offset shared by every point (the same rocks in every evaluation), which the
  // constant of the mean takes up: only lambda = 0.25 of it is independent. With lambda fitted
  // the emulator finds that part, its band still holds the (offset) function, and the band is
  // narrower than with the whole s^2 taken as independent. Where all of it is independent,
  // lambda comes back near 1.
  const int n = 150;
  const Eigen::MatrixXd u = uniform_points(n, 2, 81);
  auto data_with = [&](double independent_sd, double shared, std::uint64_t seed) {
    Rng rng(seed);
    GpData d;
    d.u = u;
    d.y.resize(n);
    d.noise_variance = Eigen::VectorXd::Constant(n, 0.01);
    for (int i = 0; i < n; ++i) d.y(i) = quadratic(u.row(i).transpose()) + shared + independent_sd * rng.normal_box_muller();
    return d;
  };
  GpOptions scaled;
  scaled.fit_noise_scale = true;
  const double shared = 0.087;  // sqrt(0.75) x 0.1
  const GpData part = data_with(0.05, shared, 82);
  const GpEmulator g = fit_gp_emulator(part, scaled), whole = fit_gp_emulator(part, GpOptions{});
  REQUIRE(g.ok());
  REQUIRE(whole.ok());
  const double lambda = std::exp(g.hyperparameters().log_noise_scale);
  INFO("lambda " << lambda << "; " << g.message());
  CHECK(lambda > 0.12);
  CHECK(lambda < 0.5);
  CHECK(g.log_marginal_likelihood() > whole.log_marginal_likelihood());
  const Eigen::MatrixXd t = uniform_points(400, 2, 83);
  int inside = 0;
  double band = 0.0, band_whole = 0.0;
  for (int i = 0; i < 400; ++i) {
    const Eigen::VectorXd v = t.row(i).transpose();
    const GpPrediction p = g.predict(v);
    if (std::abs(p.mean - quadratic(v) - shared) <= 1.96 * std::sqrt(p.latent_variance)) ++inside;
    band += std::sqrt(p.latent_variance) / 400.0;
    band_whole += std::sqrt(whole.predict(v).latent_variance) / 400.0;
  }
  INFO("inside " << inside << " of 400; mean band sd " << band << " against " << band_whole << " with lambda = 1");
  CHECK(inside >= 360);
  CHECK(band < 0.8 * band_whole);
  // A new evaluation's own noise is scaled alike.
  const GpPrediction p = g.predict(t.row(0).transpose(), 0.01);
  CHECK(p.observation_variance == Approx(p.latent_variance + lambda * 0.01));
  // All of the given noise independent: lambda near its upper bound of 1.
  const GpEmulator all = fit_gp_emulator(data_with(0.1, 0.0, 84), scaled);
  REQUIRE(all.ok());
  INFO("lambda with all the noise independent " << std::exp(all.hyperparameters().log_noise_scale));
  CHECK(std::exp(all.hyperparameters().log_noise_scale) > 0.6);
}
