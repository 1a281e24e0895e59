#include "estimators/prestress_gate.h"

#include <algorithm>
#include <cmath>

namespace sma::est {

PrestressGate::PrestressGate(const Options& o) : o_(o) { reset(); }

void PrestressGate::reset() {
    nis_.reset(o_.nisWindow);
    level_.reset(o_.levelWindow);
    levelMean_ = 0;
    open_ = true;
}

void PrestressGate::observe(double nis, int zone, double driftSds, double shift, double shiftSd) {
    // The monitor's three rules, as it applies them (model_adequacy_monitor.cpp): the windows'
    // means once full, the level window over the passive samples only.
    const double nisMean = nis_.push(nis);
    if (zone == 0) levelMean_ = level_.push(nis);
    if (nisMean > o_.nisLimit || levelMean_ > o_.levelLimit || driftSds > o_.driftLimit) open_ = false;
    if (shiftSd < o_.anchorSd && std::abs(shift) > o_.maxShift) open_ = false;
}

} // namespace sma::est
