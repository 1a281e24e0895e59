#include "estimators/prestress_gate.h"

#include <cmath>

namespace sma::est {

namespace {
const std::vector<std::string> kWatched{"h_scale", "cv_scale", "dTtr_C", "Rs_ohm", "Ks_scale"};
} // namespace

PrestressGate::PrestressGate(const MaterialParams& set, const Options& o) : o_(o), monitor_(set, kWatched) { reset(); }

void PrestressGate::reset() {
    monitor_.reset();
    open_ = true;
}

void PrestressGate::observe(const Estimate& withoutP, double shift, double shiftSd) {
    if (!open_) return;  // out for good: nothing left to watch
    // Any of the monitor's rules (drift, NIS, NIS at the levels) on the mixture without P; its
    // statistics only (a warning's text would allocate inside the filter's step).
    if (monitor_.observe(withoutP, true).any()) open_ = false;
    if (shiftSd < o_.anchorSd && std::abs(shift) > o_.maxShift) open_ = false;
}

} // namespace sma::est
