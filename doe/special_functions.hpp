#pragma once
// Distribution functions that the analysis needs (F and t tests, Lenth's margins, half-normal
// plots), written out so that doe/ needs nothing beyond the standard library and Eigen.
//
// Everything rests on the regularised incomplete beta function I_x(a, b), evaluated by its
// continued fraction (Abramowitz & Stegun 26.5.8) with the modified Lentz algorithm
// (Press et al., Numerical Recipes, 3rd ed., section 6.4), using the symmetry
// I_x(a, b) = 1 - I_{1-x}(b, a) where the fraction converges slowly.
//   F distribution:  P(F <= f; d1, d2) = I_{d1 f / (d1 f + d2)}(d1/2, d2/2)      (A&S 26.6.2)
//   t distribution:  P(|T| >= t; v)    = I_{v / (v + t^2)}(v/2, 1/2)            (A&S 26.7.1)
// Quantiles are found by safeguarded bisection/Newton on the CDF, so they are as accurate as
// the CDF itself (about 1e-12 relative).
namespace bpmcal::doe {

// Regularised incomplete beta I_x(a, b) for a, b > 0 and 0 <= x <= 1.
double incomplete_beta(double x, double a, double b);

// Snedecor F distribution with d1, d2 degrees of freedom (may be non-integer, > 0).
double f_cdf(double f, double d1, double d2);
double f_sf(double f, double d1, double d2);  // upper tail 1 - cdf, computed without cancellation
double f_quantile(double p, double d1, double d2);

// Student t distribution with v > 0 degrees of freedom.
double t_cdf(double t, double v);
double t_two_sided_p(double t, double v);  // P(|T| >= |t|)
double t_quantile(double p, double v);     // inverse of t_cdf, 0 < p < 1

// Standard normal distribution.
double normal_cdf(double z);
double normal_quantile(double p);  // 0 < p < 1, Newton on the erfc-based CDF

}  // namespace bpmcal::doe
