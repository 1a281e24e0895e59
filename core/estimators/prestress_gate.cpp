#include "estimators/prestress_gate.h"

#include <algorithm>
#include <cmath>

namespace sma::est {

PrestressGate::PrestressGate(const Options& o) : o_(o) { reset(); }

void PrestressGate::Ring::reset(int n) {
    v.assign(static_cast<std::size_t>(std::max(1, n)), 0.0);
    next = 0;
    seen = 0;
    sum = 0;
}

double PrestressGate::Ring::push(double x) {
    sum += x - v[next];
    v[next] = x;
    next = (next + 1) % v.size();
    ++seen;
    return full() ? sum / static_cast<double>(v.size()) : 0.0;
}

void PrestressGate::reset() {
    nis_.reset(o_.nisWindow);
    level_.reset(o_.levelWindow);
    levelMean_ = 0;
    latched_ = anchored_ = false;
    open_ = true;
    anchor_ = 0;
}

void PrestressGate::observe(double nis, int zone, double driftSds, double shift, double shiftSd) {
    // P's own shift, in prior sds: beyond maxShift, or walking off where it was first pinned down.
    if (std::abs(shift) > o_.maxShift && shiftSd < o_.anchorSd) latched_ = true;
    if (!anchored_ && shiftSd < o_.anchorSd) {
        anchored_ = true;
        anchor_ = shift;
    }
    if (anchored_ && std::abs(shift - anchor_) > o_.maxWalk) latched_ = true;
    const double nisMean = nis_.push(nis);
    if (zone == 0) levelMean_ = level_.push(nis);
    // Each statistic as a share of the limit at which the monitor fires.
    const double share = std::max({nisMean / o_.nisLimit, levelMean_ / o_.levelLimit, driftSds / o_.driftLimit});
    if (o_.latch && share > 1.0) latched_ = true;
    lastShare_[0] = nisMean / o_.nisLimit; lastShare_[1] = levelMean_ / o_.levelLimit; lastShare_[2] = driftSds / o_.driftLimit;
    open_ = !latched_ && share <= o_.nearShare && (!o_.waitForLevel || level_.full());
}

} // namespace sma::est
