#include "calibration/linear_fit.h"

#include <cmath>
#include <stdexcept>

#include "calibration/calibration_input.h"
#include "calibration/student_t.h"

namespace sma::cal {

std::pair<double, double> LinearFit::slopeInterval(double confidence) const {
    const double t = studentTQuantile(0.5 + 0.5 * confidence, static_cast<double>(n - 2));
    return {slope - t * slopeSe, slope + t * slopeSe};
}

LinearFit fitLine(const std::vector<double>& x, const std::vector<double>& y, const std::string& source,
                  const std::string& xName, const std::string& yName) {
    if (x.size() != y.size())
        throw std::invalid_argument((source.empty() ? "<data>" : source) + ": " + xName + " and " + yName +
                                    " have different lengths");
    requireAtLeast(x.size(), 3, "a straight-line fit with a confidence interval", source);
    requireNotConstant(x, xName, source);
    requireNotConstant(y, yName, source);
    const std::size_t n = x.size();
    // Two passes (means first) keep Sxx accurate when x sits far from zero.
    double mx = 0, my = 0;
    for (std::size_t i = 0; i < n; ++i) {
        mx += x[i];
        my += y[i];
    }
    mx /= n;
    my /= n;
    double sxx = 0, sxy = 0, syy = 0;
    for (std::size_t i = 0; i < n; ++i) {
        const double dx = x[i] - mx, dy = y[i] - my;
        sxx += dx * dx;
        sxy += dx * dy;
        syy += dy * dy;
    }
    LinearFit f;
    f.n = n;
    f.slope = sxy / sxx;
    f.intercept = my - f.slope * mx;
    f.residuals.resize(n);
    double sse = 0;
    for (std::size_t i = 0; i < n; ++i) {
        f.residuals[i] = y[i] - (f.intercept + f.slope * x[i]);
        sse += f.residuals[i] * f.residuals[i];
    }
    f.r2 = syy > 0 ? 1.0 - sse / syy : 1.0;
    const double s2 = sse / static_cast<double>(n - 2);
    f.residualSd = std::sqrt(s2);
    f.slopeSe = std::sqrt(s2 / sxx);
    f.interceptSe = std::sqrt(s2 * (1.0 / n + mx * mx / sxx));
    return f;
}

} // namespace sma::cal
