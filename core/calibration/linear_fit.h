#pragma once
// Ordinary least squares y = intercept + slope x with the textbook statistics (the linear fits
// of 4.3.2 and 4.4.2): standard errors from the residual variance with n - 2 degrees of freedom
// and t-distribution confidence intervals.
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

namespace sma::cal {

struct LinearFit {
    double slope = 0, intercept = 0;
    double r2 = 0;                 // 1 - SSE / Syy
    double residualSd = 0;         // sqrt(SSE / (n - 2))
    double slopeSe = 0, interceptSe = 0;
    std::size_t n = 0;
    std::vector<double> residuals; // y_i - (intercept + slope x_i)

    // Two-sided interval of the slope at the given confidence (e.g. 0.95).
    std::pair<double, double> slopeInterval(double confidence) const;
};

// Throws std::invalid_argument (prefixed by source) for fewer than 3 points, mismatched sizes,
// a constant x (xName) or a constant y (yName). Values must be finite (checked by the caller).
LinearFit fitLine(const std::vector<double>& x, const std::vector<double>& y, const std::string& source = {},
                  const std::string& xName = "x", const std::string& yName = "y");

} // namespace sma::cal
