#pragma once
// Student's t distribution, for the confidence intervals of the least-squares fits
// (stiffness 4.3.2, modulus 4.4.2). Written here because core uses no statistics library:
// the CDF through the regularized incomplete beta function (continued fraction, modified
// Lentz), the quantile by bisection on the CDF (monotone, so it cannot fail to converge).

namespace sma::cal {

// Regularized incomplete beta I_x(a, b), a, b > 0, x in [0, 1].
double regularizedIncompleteBeta(double a, double b, double x);

// P(T <= t) for T ~ t with dof > 0 degrees of freedom.
double studentTCdf(double t, double dof);

// The t with P(T <= t) = p, p in (0, 1); e.g. studentTQuantile(0.975, 6) = 2.446912.
// Throws std::invalid_argument for p outside (0, 1) or dof <= 0.
double studentTQuantile(double p, double dof);

} // namespace sma::cal
