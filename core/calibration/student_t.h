#pragma once
// Student's t distribution, for the confidence intervals of the least-squares fits
// (stiffness 4.3.2, modulus 4.4.2): Boost.Math's students_t (header-only, Debian's
// libboost-math1.81-dev) behind the two functions the fits use.

namespace sma::cal {

// P(T <= t) for T ~ t with dof > 0 degrees of freedom. NaN for a NaN t.
// Throws std::invalid_argument for dof <= 0.
double studentTCdf(double t, double dof);

// The t with P(T <= t) = p, p in (0, 1); e.g. studentTQuantile(0.975, 6) = 2.446912.
// Throws std::invalid_argument for p outside (0, 1) or dof <= 0.
double studentTQuantile(double p, double dof);

} // namespace sma::cal
