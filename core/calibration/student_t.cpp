#include "calibration/student_t.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <boost/math/distributions/students_t.hpp>

namespace sma::cal {

double studentTCdf(double t, double dof) {
    if (!(dof > 0)) throw std::invalid_argument("Student t: degrees of freedom must be > 0");
    if (std::isnan(t)) return std::numeric_limits<double>::quiet_NaN();
    if (std::isinf(t)) return t > 0 ? 1.0 : 0.0;
    return boost::math::cdf(boost::math::students_t_distribution<double>(dof), t);
}

double studentTQuantile(double p, double dof) {
    if (!(p > 0 && p < 1)) throw std::invalid_argument("Student t quantile: p must be in (0, 1), got " + std::to_string(p));
    if (!(dof > 0)) throw std::invalid_argument("Student t quantile: degrees of freedom must be > 0");
    return boost::math::quantile(boost::math::students_t_distribution<double>(dof), p);
}

} // namespace sma::cal
