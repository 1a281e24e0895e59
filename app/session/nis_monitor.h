#pragma once
// Filter health from the normalized innovation squared (NIS = nu^2 / S, Bar-Shalom et al.,
// "Estimation with Applications to Tracking and Navigation", 5.4): for a consistent filter
// with a scalar measurement NIS is chi-square with 1 degree of freedom, so the mean over a
// window of N samples lies within the two-sided 95 % chi-square(N)/N bounds. Above: the
// filter is overconfident (Q or R too small, model mismatch); below: too cautious.
#include <cstddef>
#include <vector>

namespace sma::app {

enum class NisHealth { Unknown, Ok, High, Low };
const char* toString(NisHealth h);

class NisMonitor {
public:
    explicit NisMonitor(std::size_t window = 200);
    void add(double nis); // NaN / non-positive (no measurement) is ignored
    void reset();
    double mean() const;  // over the window; NaN until it has samples
    NisHealth health() const;
    double lowerBound() const { return lo_; }
    double upperBound() const { return hi_; }

private:
    std::vector<double> ring_;
    std::size_t next_ = 0, count_ = 0;
    double sum_ = 0.0;
    double lo_, hi_;
};

} // namespace sma::app
