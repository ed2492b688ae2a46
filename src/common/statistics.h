#pragma once
// Distribution functions used by the statistical tests (RAIM, Doppler FDE, ambiguity
// validation, innovation gates): standard normal and chi-square.

namespace canyon {

/// Standard normal quantile Phi^-1(p), p in (0, 1).
double normalQuantile(double p);
/// Chi-square quantile with dof degrees of freedom, p in (0, 1).
double chiSquareQuantile(double p, int dof);
/// Chi-square CDF, the regularised lower incomplete gamma P(dof/2, x/2).
double chiSquareCdf(double x, int dof);

}  // namespace canyon
