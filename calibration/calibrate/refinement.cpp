#include "calibration/calibrate/refinement.hpp"

#include "calibration/calibrate/regression_jacobian.hpp"

#include <ceres/ceres.h>
#include <ceres/covariance.h>

#include <algorithm>
#include <cmath>

namespace bpmcal::calib {

namespace {

// Residuals of the active parameters u by virtual tests, Jacobian by central differences
// (one-sided at a bound).
class SimulatedResiduals : public ceres::CostFunction {
public:
  SimulatedResiduals(Evaluator& ev, const CalibrationSpec& spec, const std::vector<double>& base,
                     const std::vector<int>& active, bool standardised)
      : ev_(ev), spec_(spec), base_(base), active_(active), standardised_(standardised) {
    // The covariance's Jacobian at the final point is part of the result: it may run past the
    // budget (by at most 2 p evaluations); the search itself may not.
    set_num_residuals(static_cast<int>(spec.targets.size()));
    mutable_parameter_block_sizes()->push_back(static_cast<int>(active.size()));
  }

  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    const int p = static_cast<int>(active_.size());
    const int m = num_residuals();
    std::vector<double> u(parameters[0], parameters[0] + p);
    std::vector<double> r0;
    if (!residuals_at(u, r0)) return false;
    std::copy(r0.begin(), r0.end(), residuals);
    if (jacobians && jacobians[0]) {
      const double h = spec_.refinement.step;
      for (int j = 0; j < p; ++j) {
        std::vector<double> up = u, dn = u;
        up[static_cast<std::size_t>(j)] = std::min(1.0, u[static_cast<std::size_t>(j)] + h);
        dn[static_cast<std::size_t>(j)] = std::max(-1.0, u[static_cast<std::size_t>(j)] - h);
        std::vector<double> rp, rm;
        if (!residuals_at(up, rp) || !residuals_at(dn, rm)) return false;
        const double span = up[static_cast<std::size_t>(j)] - dn[static_cast<std::size_t>(j)];
        for (int i = 0; i < m; ++i)
          jacobians[0][i * p + j] = (rp[static_cast<std::size_t>(i)] - rm[static_cast<std::size_t>(i)]) / span;
      }
    }
    return true;
  }

private:
  bool residuals_at(const std::vector<double>& u, std::vector<double>& r) const {
    std::vector<double> x = base_;
    for (std::size_t a = 0; a < active_.size(); ++a) x[static_cast<std::size_t>(active_[a])] = u[a];
    const std::string key = evaluation_key(ev_.natural_of(x));
    bool known = false;
    for (const auto& h : ev_.history()) known = known || h.key == key;
    if (!known && !standardised_ && ev_.budget_left() <= 0) return false;
    const EvaluationResult e = ev_.evaluate(x, "refinement");
    r.clear();
    for (std::size_t t = 0; t < spec_.targets.size(); ++t) {
      const TargetRow& row = e.targets.rows[t];
      const double res = std::isfinite(row.residual) ? row.residual : kFailedResidual;
      if (standardised_) {
        r.push_back(std::isfinite(row.se) && row.se > 0 ? res / row.se : res / 0.05);
      } else {
        r.push_back(std::sqrt(spec_.targets[t].weight) * res);
      }
    }
    return true;
  }

  Evaluator& ev_;
  const CalibrationSpec& spec_;
  std::vector<double> base_;
  std::vector<int> active_;
  bool standardised_;
};

// r = r0 + J (u - u0): the linearisation the covariance is computed from.
class LinearResiduals : public ceres::CostFunction {
public:
  LinearResiduals(std::vector<double> jac, std::vector<double> r0, std::vector<double> u0)
      : jac_(std::move(jac)), r0_(std::move(r0)), u0_(std::move(u0)) {
    set_num_residuals(static_cast<int>(r0_.size()));
    mutable_parameter_block_sizes()->push_back(static_cast<int>(u0_.size()));
  }
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    const std::size_t m = r0_.size(), p = u0_.size();
    for (std::size_t i = 0; i < m; ++i) {
      residuals[i] = r0_[i];
      for (std::size_t j = 0; j < p; ++j) residuals[i] += jac_[i * p + j] * (parameters[0][j] - u0_[j]);
    }
    if (jacobians && jacobians[0]) std::copy(jac_.begin(), jac_.end(), jacobians[0]);
    return true;
  }

private:
  std::vector<double> jac_, r0_, u0_;
};

}  // namespace

int refinement_evaluations(int active, const RefinementOptions& o) {
  if (!o.enabled || active == 0) return 0;
  // Each accepted LM step needs the residual and a Jacobian (2p), plus the first Jacobian.
  return (2 * active + 1) * (o.max_iterations + 1);
}

RefinementResult run_refinement(Evaluator& ev, const CalibrationSpec& spec, const std::vector<int>& active) {
  RefinementResult rr;
  rr.active = active;
  const int p = static_cast<int>(active.size());
  if (!spec.refinement.enabled || p == 0 || !ev.best()) return rr;
  const EvaluationResult best = *ev.best();
  rr.ran = true;
  rr.start = best.coded;
  rr.start_objective = best.objective;
  std::vector<double> u;
  for (int a : active) u.push_back(best.coded[static_cast<std::size_t>(a)]);

  {
    ceres::Problem problem;
    problem.AddResidualBlock(new SimulatedResiduals(ev, spec, best.coded, active, false), nullptr, u.data());
    for (int j = 0; j < p; ++j) {
      problem.SetParameterLowerBound(u.data(), j, -1.0);
      problem.SetParameterUpperBound(u.data(), j, 1.0);
    }
    ceres::Solver::Options opt;
    opt.linear_solver_type = ceres::DENSE_QR;
    opt.max_num_iterations = spec.refinement.max_iterations;
    opt.logging_type = ceres::SILENT;
    opt.minimizer_progress_to_stdout = false;
    opt.num_threads = 1;
    opt.function_tolerance = 1e-3;
    ceres::Solver::Summary summary;
    if (spec.refinement.max_iterations > 0) ceres::Solve(opt, &problem, &summary);
    rr.summary = summary.BriefReport();
    rr.iterations = static_cast<int>(summary.iterations.size());
  }
  // The best point of the campaign after the steps (inactive parameters at their centre).
  const EvaluationResult now_best = *ev.best();
  rr.end = now_best.coded;
  rr.end_objective = now_best.objective;
  return rr;
}

void compute_covariance(Evaluator& ev, const CalibrationSpec& spec, const EvaluationResult& point, RefinementResult& rr) {
  const std::vector<int>& active = rr.active;
  const int p = static_cast<int>(active.size());
  if (!rr.ran || p == 0) return;
  const EvaluationResult& now_best = point;
  std::vector<double> u;
  for (int a : active) u.push_back(now_best.coded[static_cast<std::size_t>(a)]);

  // Covariance on the standardised residuals at the best point: their Jacobian by central
  // differences (virtual tests), handed to Ceres as a fixed linearisation r0 + J (u - u0), whose
  // covariance is (J' J)^-1.
  const int m = static_cast<int>(spec.targets.size());
  std::vector<double> jac(static_cast<std::size_t>(m * p)), r0(static_cast<std::size_t>(m));
  {
    SimulatedResiduals sr(ev, spec, now_best.coded, active, true);
    const double* params[] = {u.data()};
    double* jacs[] = {jac.data()};
    if (!sr.Evaluate(params, r0.data(), jacs)) jac.assign(jac.size(), 0.0);
  }
  // (J' J)^-1 of a Jacobian, by Ceres (SVD: a rank-deficient J fails instead of inverting noise).
  const auto covariance_of = [&](const std::vector<double>& J, std::vector<double>& c) {
    bool finite = true;
    for (double x : J) finite = finite && std::isfinite(x);
    if (!finite) return false;
    std::vector<double> uu = u;
    ceres::Problem cp;
    cp.AddResidualBlock(new LinearResiduals(J, r0, uu), nullptr, uu.data());
    ceres::Covariance::Options co;
    co.algorithm_type = ceres::DENSE_SVD;
    co.null_space_rank = -1;
    co.min_reciprocal_condition_number = 1e-12;
    ceres::Covariance cov(co);
    std::vector<std::pair<const double*, const double*>> blocks = {{uu.data(), uu.data()}};
    if (!cov.Compute(blocks, &cp)) return false;
    c.assign(static_cast<std::size_t>(p * p), 0.0);
    cov.GetCovarianceBlock(uu.data(), uu.data(), c.data());
    return true;
  };
  const auto free = spec.free_parameters();
  const auto se_natural_of = [&](const std::vector<double>& c, int i) {
    const double var = c[static_cast<std::size_t>(i * p + i)];
    const doe::Factor& f = free[static_cast<std::size_t>(active[static_cast<std::size_t>(i)])]->factor;
    const double v = doe::to_natural(f, u[static_cast<std::size_t>(i)]);
    return (var > 0 ? std::sqrt(var) : 0.0) * doe::natural_per_coded(f, v);
  };

  std::vector<double> c;
  bool ok = covariance_of(jac, c);
  if (ok)
    for (int i = 0; i < p; ++i) rr.se_natural_central.push_back(se_natural_of(c, i));
  rr.jacobian = "central differences";
  if (spec.refinement.jacobian_radius > 0.0) {
    // The plane through the evaluations near the result, the stencil above among them.
    const EvaluationResult centre = ev.evaluate(now_best.coded, "refinement");  // the plan's rocks (stored)
    std::vector<bool> distance;
    for (const TargetWeight& w : spec.targets) distance.push_back(target_is_distance(w.kind));
    const RegressionJacobian rj =
        regression_jacobian(ev.history(), centre, active, distance, spec.refinement.jacobian_radius);
    rr.jacobian_points = rj.points;
    rr.jacobian_radius = rj.radius;
    std::vector<double> cr;
    if (rj.ok && covariance_of(rj.jac, cr)) {
      rr.jacobian = "regression";
      rr.jitter = rj.jitter;
      c = cr;
      ok = true;
    }
    // The plane through all of the model's evaluations after screening. Where a ridge bends
    // (a twin with the spread of bond strengths free, 464 lab rocks), the near plane saw the
    // ridge's local direction and claimed `sigma_c` to 4 %; it was 23 % off, and the slopes
    // over all 43 evaluations give 17 %. Where the targets are nearly planes the region's
    // standard errors are the smaller ones (the same twins with the spread known: 2.9 against
    // 4.2 %). A standard error is a claim; the larger of the two is the one made.
    if (ok && rr.jacobian == "regression") {
      std::vector<EvaluationResult> after;
      for (const EvaluationResult& e : ev.history())
        if (e.stage != "screening") after.push_back(e);
      const RegressionJacobian rg = regression_jacobian(after, centre, active, distance, 1e9);
      std::vector<double> cg;
      if (rg.ok && covariance_of(rg.jac, cg)) {
        rr.region_points = rg.points;
        for (int i = 0; i < p; ++i) {
          rr.se_natural_near.push_back(se_natural_of(c, i));
          rr.se_natural_region.push_back(se_natural_of(cg, i));
        }
        c = with_larger_variances(c, cg, p);
      }
    }
  }
  if (ok) {
    rr.covariance_ok = true;
    rr.correlation.assign(static_cast<std::size_t>(p), std::vector<double>(static_cast<std::size_t>(p), 0.0));
    std::vector<double> values;
    for (int i = 0; i < p; ++i) {
      const double var = c[static_cast<std::size_t>(i * p + i)];
      const double se = var > 0 ? std::sqrt(var) : 0.0;
      rr.se_coded.push_back(se);
      const doe::Factor& f = free[static_cast<std::size_t>(active[static_cast<std::size_t>(i)])]->factor;
      values.push_back(doe::to_natural(f, u[static_cast<std::size_t>(i)]));
      rr.se_natural.push_back(se_natural_of(c, i));
      rr.identifiable.push_back(var > 0 && se < 1.0);
      for (int j = 0; j < p; ++j) {
        const double vi = c[static_cast<std::size_t>(i * p + i)], vj = c[static_cast<std::size_t>(j * p + j)];
        rr.correlation[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)] =
            vi > 0 && vj > 0 ? c[static_cast<std::size_t>(i * p + j)] / std::sqrt(vi * vj) : 0.0;
      }
    }
    rr.ridges = parameter_ridges(values, rr.se_natural, rr.correlation);
  } else {
    rr.note = "the covariance could not be computed (the Jacobian is rank deficient): the targets do not "
              "determine every active parameter";
    rr.identifiable.assign(static_cast<std::size_t>(p), false);
  }
}

}  // namespace bpmcal::calib
