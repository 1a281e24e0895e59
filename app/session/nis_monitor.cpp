#include "app/session/nis_monitor.h"

#include <cmath>
#include <limits>

namespace sma::app {

const char* toString(NisHealth h) {
    switch (h) {
    case NisHealth::Unknown: return "-";
    case NisHealth::Ok: return "ok";
    case NisHealth::High: return "high";
    case NisHealth::Low: return "low";
    }
    return "-";
}

NisMonitor::NisMonitor(std::size_t window) : ring_(window > 10 ? window : 10) {
    // Wilson-Hilferty: chi2_N quantile ~ N (1 - 2/(9N) + z sqrt(2/(9N)))^3, z = 1.96.
    const double n = double(ring_.size());
    const double a = 2.0 / (9.0 * n);
    lo_ = std::pow(1.0 - a - 1.96 * std::sqrt(a), 3);
    hi_ = std::pow(1.0 - a + 1.96 * std::sqrt(a), 3);
}

void NisMonitor::add(double nis) {
    if (!(nis > 0) || !std::isfinite(nis)) return;
    if (count_ == ring_.size()) sum_ -= ring_[next_];
    else ++count_;
    ring_[next_] = nis;
    sum_ += nis;
    next_ = (next_ + 1) % ring_.size();
}

void NisMonitor::reset() {
    next_ = count_ = 0;
    sum_ = 0.0;
}

double NisMonitor::mean() const {
    return count_ ? sum_ / double(count_) : std::numeric_limits<double>::quiet_NaN();
}

NisHealth NisMonitor::health() const {
    if (count_ < ring_.size() / 2) return NisHealth::Unknown;
    const double m = mean();
    if (m > hi_) return NisHealth::High;
    if (m < lo_) return NisHealth::Low;
    return NisHealth::Ok;
}

} // namespace sma::app
